//! The rod: its mesh (element lengths) and its sections (stiffnesses per element).

/// Stiffnesses of a section: bending `A` about body x, `B` about body y (N m²),
/// torsion `C` (N m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    pub a: f64,
    pub b: f64,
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

    pub fn as_array(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }
}

/// Why a rod description was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum RodError {
    /// Zero elements, or sections not matching the elements.
    Elements { elements: usize, sections: usize },
    /// An element length that is not positive and finite.
    ElementLength { element: usize, value: f64 },
    /// A stiffness that is not positive and finite.
    Stiffness {
        element: usize,
        which: &'static str,
        value: f64,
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
        }
    }
}

impl std::error::Error for RodError {}

/// A meshed rod: element `e` joins nodes `e` and `e + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rod {
    element_lengths: Vec<f64>,
    sections: Vec<Section>,
}

impl Rod {
    /// A rod of `length` m split into `elements` equal elements of one section.
    pub fn uniform(length: f64, elements: usize, section: Section) -> Result<Rod, RodError> {
        let h = length / elements.max(1) as f64;
        Rod::new(vec![h; elements], vec![section; elements])
    }

    /// A rod from its element lengths and per-element sections.
    pub fn new(element_lengths: Vec<f64>, sections: Vec<Section>) -> Result<Rod, RodError> {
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
        Ok(Rod {
            element_lengths,
            sections,
        })
    }

    pub fn elements(&self) -> usize {
        self.element_lengths.len()
    }

    pub fn element_length(&self, e: usize) -> f64 {
        self.element_lengths[e]
    }

    pub fn section(&self, e: usize) -> Section {
        self.sections[e]
    }

    pub fn length(&self) -> f64 {
        self.element_lengths.iter().sum()
    }

    /// Arc length of every node, from P0.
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
