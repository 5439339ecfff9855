//! The rod: its mesh (element lengths), its sections (stiffnesses per element),
//! and the joints where the section (or, asked for by the caller, another
//! property of the rod such as its intrinsic curvature) changes.
//!
//! The discrete element takes the curvature (`Q`) as its nodal unknown and
//! computes each end moment with its own stiffness, so two elements of different
//! stiffness must not share a node: the moment would jump there by
//! `(K_right - K_left) w`, a spurious point moment. [`Rod::new`] therefore puts a
//! zero-length joint between any two neighbouring elements whose sections differ:
//! two coincident nodes tied by continuity of position, attitude, force and
//! internal moment (`docs/discretisation.md`, "Joints"). To the layout a joint is
//! one more element slot (it joins nodes `e` and `e + 1` and has 14 rows), so the
//! unknown ordering and the block-banded structure are unchanged.
//!
//! An intrinsic curvature that jumps between two elements makes the same
//! spurious moment, `K (w0_right - w0_left)`, so a rod whose curvature varies
//! is built with [`Rod::with_joints_before`], naming the elements where it
//! changes.

/// Stiffnesses of a section: bending `A` about body x, `B` about body y (N m²),
/// torsion `C` (N m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Bending stiffness `A` about body x (N m²).
    pub a: f64,
    /// Bending stiffness `B` about body y (N m²).
    pub b: f64,
    /// Torsional stiffness `C` (N m²).
    pub c: f64,
}

impl Section {
    /// An isotropic section, `A = B`.
    pub fn isotropic(bending: f64, torsion: f64) -> Section {
        Section {
            a: bending,
            b: bending,
            c: torsion,
        }
    }

    /// `[A, B, C]` (N m²), the diagonal of `K`.
    pub fn as_array(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }

    /// `A = B` to round-off: the two bending modes are degenerate (the roll
    /// gauge of both-pinned rods, and buckling through a double eigenvalue).
    pub fn is_isotropic(&self) -> bool {
        (self.a - self.b).abs() <= 1e-12 * self.a.abs().max(self.b.abs())
    }
}

/// Why a rod description was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum RodError {
    /// Zero elements, or sections not matching the elements.
    Elements {
        /// Number of element lengths given.
        elements: usize,
        /// Number of sections given.
        sections: usize,
    },
    /// An element length that is not positive and finite.
    ElementLength {
        /// Index of the element (0-based, as given).
        element: usize,
        /// Its length (m).
        value: f64,
    },
    /// A stiffness that is not positive and finite.
    Stiffness {
        /// Index of the element (0-based, as given).
        element: usize,
        /// Which stiffness: `"A"`, `"B"` or `"C"`.
        which: &'static str,
        /// Its value (N m²).
        value: f64,
    },
    /// A joint asked for before an element that has no element before it.
    JointBefore {
        /// The index given (0-based, of the element lengths).
        element: usize,
        /// Number of elements given.
        elements: usize,
    },
}

impl std::fmt::Display for RodError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RodError::Elements { elements, sections } => write!(
                f,
                "rod: {elements} elements with {sections} sections; a rod needs at least 1 element and one section per element"
            ),
            RodError::ElementLength { element, value } => {
                write!(
                    f,
                    "rod: element {element} has length {value} m; lengths must be positive and finite"
                )
            }
            RodError::Stiffness {
                element,
                which,
                value,
            } => write!(
                f,
                "rod: element {element} has {which} = {value} N m^2; stiffnesses must be positive and finite"
            ),
            RodError::JointBefore { element, elements } => write!(
                f,
                "rod: a joint before element {element} of {elements}; a joint goes between two elements, before element 1 to {}",
                elements.saturating_sub(1)
            ),
        }
    }
}

impl std::error::Error for RodError {}

/// A meshed rod: element slot `e` joins nodes `e` and `e + 1`. A slot is an
/// element of positive length or a zero-length joint between two sections of
/// different stiffness (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Rod {
    /// Per slot; 0 for a joint.
    element_lengths: Vec<f64>,
    /// Per slot; a joint holds the section on its P0 side (the section of the
    /// node it starts from).
    sections: Vec<Section>,
    /// Per slot: the index of the element in the lengths given to [`Rod::new`]
    /// (for a joint, the element on its P0 side).
    given: Vec<usize>,
    /// Per slot: whether it is a joint.
    joints: Vec<bool>,
    /// The given elements a joint was asked for before
    /// ([`Rod::with_joints_before`]), sorted, without repeats.
    joints_before: Vec<usize>,
}

impl Rod {
    /// A rod of `length` m split into `elements` equal elements of one section.
    pub fn uniform(length: f64, elements: usize, section: Section) -> Result<Rod, RodError> {
        let h = length / elements.max(1) as f64;
        Rod::new(vec![h; elements], vec![section; elements])
    }

    /// A rod from its element lengths and per-element sections, with a joint
    /// between every two neighbouring elements whose sections differ (so
    /// [`Rod::elements`] then counts more slots than `element_lengths` has).
    pub fn new(element_lengths: Vec<f64>, sections: Vec<Section>) -> Result<Rod, RodError> {
        Rod::with_joints_before(element_lengths, sections, &[])
    }

    /// [`Rod::new`] with a joint also before every given element listed in
    /// `joints_before` (indices into `element_lengths`, from 1): where a
    /// property the sections do not hold, the intrinsic curvature, changes
    /// between elements of one section. An index already at a change of
    /// section adds nothing; index 0 or past the last element is refused.
    pub fn with_joints_before(
        element_lengths: Vec<f64>,
        sections: Vec<Section>,
        joints_before: &[usize],
    ) -> Result<Rod, RodError> {
        if element_lengths.is_empty() || element_lengths.len() != sections.len() {
            return Err(RodError::Elements {
                elements: element_lengths.len(),
                sections: sections.len(),
            });
        }
        for (e, &h) in element_lengths.iter().enumerate() {
            if !(h.is_finite() && h > 0.0) {
                return Err(RodError::ElementLength {
                    element: e,
                    value: h,
                });
            }
        }
        for (e, s) in sections.iter().enumerate() {
            for (which, value) in [("A", s.a), ("B", s.b), ("C", s.c)] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(RodError::Stiffness {
                        element: e,
                        which,
                        value,
                    });
                }
            }
        }
        if let Some(&element) = joints_before
            .iter()
            .find(|&&e| e == 0 || e >= element_lengths.len())
        {
            return Err(RodError::JointBefore {
                element,
                elements: element_lengths.len(),
            });
        }
        let mut asked = joints_before.to_vec();
        asked.sort_unstable();
        asked.dedup();
        let mut rod = Rod {
            element_lengths: Vec::with_capacity(element_lengths.len()),
            sections: Vec::with_capacity(sections.len()),
            given: Vec::with_capacity(sections.len()),
            joints: Vec::with_capacity(sections.len()),
            joints_before: asked,
        };
        for (e, (&h, &section)) in element_lengths.iter().zip(&sections).enumerate() {
            // Any difference at all: a joint between equal sections would be
            // the identity, so there is no tolerance to choose.
            if e > 0 && (section != sections[e - 1] || rod.joints_before.binary_search(&e).is_ok())
            {
                rod.element_lengths.push(0.0);
                rod.sections.push(sections[e - 1]);
                rod.given.push(e - 1);
                rod.joints.push(true);
            }
            rod.element_lengths.push(h);
            rod.sections.push(section);
            rod.given.push(e);
            rod.joints.push(false);
        }
        Ok(rod)
    }

    /// Number of element slots (elements and joints): the layout's elements.
    pub fn elements(&self) -> usize {
        self.element_lengths.len()
    }

    /// Length of slot `e` (m); 0 for a joint.
    pub fn element_length(&self, e: usize) -> f64 {
        self.element_lengths[e]
    }

    /// The section of slot `e`; for a joint, the section on its P0 side. This is
    /// the section of node `e` as the start of slot `e`.
    pub fn section(&self, e: usize) -> Section {
        self.sections[e]
    }

    /// Whether slot `e` is a joint.
    pub fn is_joint(&self, e: usize) -> bool {
        self.joints[e]
    }

    /// The sections on the P0 and PL sides of slot `e`, when it is a joint.
    pub fn joint_sections(&self, e: usize) -> Option<(Section, Section)> {
        (self.joints[e] && e + 1 < self.sections.len())
            .then(|| (self.sections[e], self.sections[e + 1]))
    }

    /// The given elements a joint was asked for before
    /// ([`Rod::with_joints_before`]), sorted: what a rod rebuilt from the same
    /// elements passes again to keep its joints.
    pub fn joints_before(&self) -> &[usize] {
        &self.joints_before
    }

    /// Whether a joint separates given elements `i - 1` and `i`.
    pub fn has_joint_before(&self, i: usize) -> bool {
        self.given
            .iter()
            .zip(&self.joints)
            .any(|(&g, &joint)| joint && g + 1 == i)
    }

    /// The slots that are elements (positive length), in order.
    pub fn element_slots(&self) -> Vec<usize> {
        (0..self.elements()).filter(|&e| !self.joints[e]).collect()
    }

    /// The slots that are joints, in order.
    pub fn joint_slots(&self) -> Vec<usize> {
        (0..self.elements()).filter(|&e| self.joints[e]).collect()
    }

    /// The index, in the lengths given to [`Rod::new`], of the element of slot
    /// `e` (for a joint, of the element on its P0 side).
    pub fn given_element(&self, e: usize) -> usize {
        self.given[e]
    }

    /// Total length `L` (m): the sum of the element lengths (joints have none).
    pub fn length(&self) -> f64 {
        self.element_lengths.iter().sum()
    }

    /// Arc length of every node, from P0 (the two nodes of a joint share theirs).
    pub fn node_s(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(self.elements() + 1);
        let mut acc = 0.0;
        s.push(0.0);
        for h in &self.element_lengths {
            acc += h;
            s.push(acc);
        }
        s
    }

    /// The largest bending stiffness along the rod (for scaling).
    pub fn max_bending(&self) -> f64 {
        self.sections
            .iter()
            .map(|s| s.a.max(s.b))
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_joint_goes_between_different_sections_only() {
        let (s1, s2) = (
            Section::isotropic(100.0, 80.0),
            Section::isotropic(100.0, 240.0),
        );
        let rod = Rod::new(vec![1.0, 2.0, 3.0, 4.0], vec![s1, s1, s2, s2]).unwrap();
        assert_eq!(rod.elements(), 5);
        assert_eq!(rod.joint_slots(), [2]);
        assert_eq!(rod.element_slots(), [0, 1, 3, 4]);
        assert_eq!(rod.joint_sections(2), Some((s1, s2)));
        assert_eq!(rod.joint_sections(1), None);
        // The joint's section is its P0 side's, as for the node it starts from.
        assert_eq!(rod.section(2), s1);
        assert_eq!(rod.element_length(2), 0.0);
        assert_eq!(rod.node_s(), [0.0, 1.0, 3.0, 3.0, 6.0, 10.0]);
        assert_eq!(
            (0..5).map(|e| rod.given_element(e)).collect::<Vec<_>>(),
            [0, 1, 1, 2, 3]
        );
        assert_eq!(rod.length(), 10.0);
        // One section: no joints, the slots are the elements.
        let uniform = Rod::uniform(10.0, 4, s1).unwrap();
        assert!(uniform.joint_slots().is_empty() && uniform.elements() == 4);
    }

    #[test]
    fn a_joint_goes_where_asked_between_equal_sections() {
        let s1 = Section::isotropic(100.0, 80.0);
        let s2 = Section::isotropic(200.0, 80.0);
        let rod = Rod::with_joints_before(vec![1.0; 4], vec![s1, s1, s2, s2], &[1, 2, 1]).unwrap();
        // Before element 1 (asked), before element 2 (asked and a change of
        // section: one joint).
        assert_eq!(rod.joint_slots(), [1, 3]);
        assert_eq!(rod.joints_before(), [1, 2]);
        assert!(rod.has_joint_before(1) && rod.has_joint_before(2) && !rod.has_joint_before(3));
        assert_eq!(rod.joint_sections(1), Some((s1, s1)));
        for bad in [0, 4] {
            assert_eq!(
                Rod::with_joints_before(vec![1.0; 4], vec![s1; 4], &[bad]),
                Err(RodError::JointBefore {
                    element: bad,
                    elements: 4
                })
            );
        }
    }
}
