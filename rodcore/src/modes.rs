//! Natural frequencies and mode shapes of small vibrations about an
//! equilibrium.
//!
//! The rod's equations with inertia: the force balance `n' + f = ρA r̈` (plus
//! the added mass of the water, normal to the tangent) and the moment balance
//! `m' + r' × n + μ = d/dt(I ω)`. Linearised about the static state `x` with
//! `δx = φ sin(ωt)`, the element rows gain `ω² M φ`, with `M` the mass of the
//! midpoint rule on each element of length `h`: `h/2 (m I + m_a (I - t tᵀ))`
//! on the force rows against the displacements of its two nodes, and
//! `h/2 A(q̄) diag(I1, I2, I3) A(q̄)ᵀ` on the moment rows against the two
//! nodes' spins `2 vec(δq ⊗ conj(q))`. So `J φ = -ω² M φ`, `J` the static
//! Jacobian (the end rows keep their prescribed values: a prescribed
//! displacement is held, a prescribed dead load stays as it is). The lowest
//! frequencies are the largest eigenvalues `μ = -1/ω²` of `J⁻¹ M`, found by
//! subspace iteration with the factors of `J` (one factorisation) and a
//! Rayleigh-Ritz step on the subspace.
//!
//! Midpoint models only: the Hermite elements' force rows are not the
//! midpoint rule's, so their mass is another matrix ([`ModesError::Scheme`]).
//! For loads that are not conservative (follower loads, drag) the
//! eigenvalues need not be real; the complex ones are skipped and counted
//! ([`Modes::complex`]).

use std::fmt;

use crate::assembly::System;
use crate::eigen;
use crate::kernel::KernelSet;
use crate::layout::rows;
use crate::model::Model;
use crate::newton::linear::{LinearError, LinearSolver};
use crate::quat;
use crate::scheme::Scheme;

/// The inertia of one element per unit length (or of the whole rod, with
/// [`RodInertia::uniform`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass per length `ρA` (kg/m), the contents' included.
    pub mass_per_length: f64,
    /// Added mass per length of the surrounding water, acting normal to the
    /// tangent (kg/m): `(C_M - 1) ρ_w π D² / 4` for a cylinder.
    pub added_mass_per_length: f64,
    /// Rotary inertia per length about the body axes d1, d2, d3 (kg m):
    /// `ρ I1`, `ρ I2`, `ρ J` (zero: no rotary inertia).
    pub rotary_per_length: [f64; 3],
}

impl Inertia {
    /// `mass_per_length` (kg/m) alone: no added mass, no rotary inertia.
    pub fn mass(mass_per_length: f64) -> Inertia {
        Inertia {
            mass_per_length,
            added_mass_per_length: 0.0,
            rotary_per_length: [0.0; 3],
        }
    }

    /// The first field that breaks its rule: `(field, value, rule)`.
    fn broken(&self) -> Option<(&'static str, f64, &'static str)> {
        let fields = [
            ("mass_per_length", self.mass_per_length),
            ("added_mass_per_length", self.added_mass_per_length),
            ("rotary_per_length[0]", self.rotary_per_length[0]),
            ("rotary_per_length[1]", self.rotary_per_length[1]),
            ("rotary_per_length[2]", self.rotary_per_length[2]),
        ];
        for (field, value) in fields {
            if !(value.is_finite() && value >= 0.0) {
                return Some((field, value, "must be finite and at least 0"));
            }
        }
        if self.mass_per_length <= 0.0 {
            return Some(("mass_per_length", self.mass_per_length, "must be positive"));
        }
        None
    }
}

/// The inertia along the rod: the same everywhere, or one [`Inertia`] for
/// each element given to [`crate::rod::Rod::new`] (in that order; the
/// joints between sections have no length and so no mass). Per element, a
/// rod through the still water line carries added mass only on its wet
/// part, and a pipe's contents only below their level.
#[derive(Clone, Debug, PartialEq)]
pub struct RodInertia(Along);

#[derive(Clone, Debug, PartialEq)]
enum Along {
    Uniform(Inertia),
    PerElement(Vec<Inertia>),
}

impl RodInertia {
    /// `inertia` on every element.
    pub fn uniform(inertia: Inertia) -> RodInertia {
        RodInertia(Along::Uniform(inertia))
    }

    /// One inertia per given element; checked against the model's elements
    /// by [`modes`].
    pub fn per_element(inertia: Vec<Inertia>) -> RodInertia {
        RodInertia(Along::PerElement(inertia))
    }

    /// The inertia of given element `e` (`None` past the end of a
    /// per-element list).
    pub fn element(&self, e: usize) -> Option<Inertia> {
        match &self.0 {
            Along::Uniform(i) => Some(*i),
            Along::PerElement(v) => v.get(e).copied(),
        }
    }

    /// Every field within its rule, and one entry per given element.
    fn check(&self, elements: usize) -> Result<(), ModesError> {
        match &self.0 {
            Along::Uniform(i) => match i.broken() {
                Some((field, value, rule)) => Err(ModesError::Inertia { field, value, rule }),
                None => Ok(()),
            },
            Along::PerElement(v) => {
                if v.len() != elements {
                    return Err(ModesError::Elements {
                        got: v.len(),
                        expected: elements,
                    });
                }
                for (element, i) in v.iter().enumerate() {
                    if let Some((field, value, rule)) = i.broken() {
                        return Err(ModesError::ElementInertia {
                            element,
                            field,
                            value,
                            rule,
                        });
                    }
                }
                Ok(())
            }
        }
    }
}

impl From<Inertia> for RodInertia {
    fn from(inertia: Inertia) -> RodInertia {
        RodInertia::uniform(inertia)
    }
}

/// Why the modes could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModesError {
    /// An inertia field breaks its rule.
    Inertia {
        /// The field.
        field: &'static str,
        /// Its value (SI).
        value: f64,
        /// The rule.
        rule: &'static str,
    },
    /// A field of one element's inertia breaks its rule.
    ElementInertia {
        /// The element (in the order given to the rod, from P0).
        element: usize,
        /// The field.
        field: &'static str,
        /// Its value (SI).
        value: f64,
        /// The rule.
        rule: &'static str,
    },
    /// A per-element inertia whose length is not the rod's element count.
    Elements {
        /// The inertias given.
        got: usize,
        /// The rod's elements.
        expected: usize,
    },
    /// The model's scheme has no mass matrix here (midpoint only).
    Scheme(Scheme),
    /// No mode was asked for, or more than the subspace can hold.
    Count {
        /// The count asked.
        count: usize,
        /// The largest allowed.
        max: usize,
    },
    /// The static Jacobian is singular: no stiffness to vibrate against.
    Singular(LinearError),
    /// The state is not one of the model's layout.
    State {
        /// The state's length.
        got: usize,
        /// The model's unknowns.
        expected: usize,
    },
}

impl fmt::Display for ModesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModesError::Inertia { field, value, rule } => {
                write!(f, "modes: {field} = {value}: {rule}")
            }
            ModesError::ElementInertia {
                element,
                field,
                value,
                rule,
            } => write!(f, "modes: element {element}: {field} = {value}: {rule}"),
            ModesError::Elements { got, expected } => write!(
                f,
                "modes: {got} element inertias for a rod of {expected} elements"
            ),
            ModesError::Scheme(s) => write!(
                f,
                "modes: the {} scheme has no mass matrix; natural frequencies need midpoint elements",
                s.name()
            ),
            ModesError::Count { count, max } => {
                write!(f, "modes: {count} modes asked; from 1 to {max}")
            }
            ModesError::Singular(e) => write!(
                f,
                "modes: the Jacobian at the equilibrium is singular ({e:?}): a critical point or a free mode"
            ),
            ModesError::State { got, expected } => {
                write!(
                    f,
                    "modes: a state of {got} unknowns for a model of {expected}"
                )
            }
        }
    }
}

impl std::error::Error for ModesError {}

/// One natural mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency (Hz).
    pub frequency: f64,
    /// Displacement of each node (m, inertial; the shape scaled to a largest
    /// displacement magnitude of 1). A repeated frequency (the two lateral
    /// planes of an isotropic section) has a plane of shapes; this is one of
    /// them.
    pub displacement: Vec<[f64; 3]>,
    /// Spin of each node's attitude (rad, inertial), with the same scale.
    pub rotation: Vec<[f64; 3]>,
}

/// The lowest natural modes, ascending in frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// The modes found, ascending.
    pub modes: Vec<Mode>,
    /// Subspace iterations run.
    pub iterations: usize,
    /// Whether every frequency reported settled to [`TOLERANCE`] relative
    /// between the last two iterations, or to the round-off floor `settled`
    /// states.
    pub converged: bool,
    /// The largest relative change of a frequency between two iterations
    /// that the frequencies are good to: at most [`TOLERANCE`], or the
    /// round-off floor of the solves with `J` (above it on a nearly slack
    /// cable, whose `J` is ill-conditioned), at most 1e-8.
    pub settled: f64,
    /// Ritz values with an imaginary part (not a real mode: loads that are not
    /// conservative) or of the wrong sign (an unstable direction), skipped.
    pub complex: usize,
}

/// Relative change of the reported frequencies between two iterations at
/// which the subspace iteration stops.
pub const TOLERANCE: f64 = 1e-12;
/// Subspace iterations at most.
pub const MAX_ITERATIONS: usize = 200;
/// Modes at most.
pub const MAX_MODES: usize = 50;

/// The `count` lowest natural modes of `model`'s equilibrium `x`.
pub fn modes(
    model: &Model,
    x: &[f64],
    set: &dyn KernelSet,
    inertia: impl Into<RodInertia>,
    count: usize,
) -> Result<Modes, ModesError> {
    let inertia = inertia.into();
    inertia.check(model.rod.element_slots().len())?;
    if model.scheme != Scheme::Midpoint {
        return Err(ModesError::Scheme(model.scheme));
    }
    if count == 0 || count > MAX_MODES {
        return Err(ModesError::Count {
            count,
            max: MAX_MODES,
        });
    }
    let mut system = System::new(model.clone(), set);
    let n = system.unknowns();
    if x.len() != n {
        return Err(ModesError::State {
            got: x.len(),
            expected: n,
        });
    }
    let mut res = vec![0.0; n];
    let mut vals = vec![0.0; system.nnz()];
    system.evaluate(x, 1.0, &mut res, Some(&mut vals));
    let mut lu =
        LinearSolver::new(n, system.row_ptr(), system.col_idx()).map_err(ModesError::Singular)?;
    lu.factor(&vals).map_err(ModesError::Singular)?;
    let mass = Mass::new(model, x, &inertia);
    let (rs, cs) = (system.row_scale().to_vec(), system.col_scale().to_vec());
    // The scaled operator `J_s⁻¹ M_s`, `M_s = R⁻¹ M C`.
    let mut scratch = vec![0.0; n];
    let mut apply = |v: &[f64], out: &mut [f64]| {
        for i in 0..n {
            scratch[i] = v[i] * cs[i];
        }
        mass.apply(&scratch, out);
        for i in 0..n {
            out[i] /= rs[i];
        }
        lu.solve(out);
    };

    let ritz = eigen::subspace(
        n,
        count,
        &mut apply,
        |mu| (-1.0 / mu).sqrt(),
        TOLERANCE,
        MAX_ITERATIONS,
    );
    let layout = model.layout;
    let modes = ritz
        .pairs
        .iter()
        .take(count)
        .map(|(mu, y)| {
            let phi: Vec<f64> = y.iter().zip(&cs).map(|(v, c)| v * c).collect();
            let mut displacement = Vec::with_capacity(layout.nodes());
            let mut rotation = Vec::with_capacity(layout.nodes());
            for node in 0..layout.nodes() {
                let o = layout.node_offset(node);
                displacement.push([phi[o], phi[o + 1], phi[o + 2]]);
                let q = [x[o + 3], x[o + 4], x[o + 5], x[o + 6]];
                let dq = [phi[o + 3], phi[o + 4], phi[o + 5], phi[o + 6]];
                rotation.push(spin(q, dq));
            }
            // Scale to a largest displacement (magnitude) of 1, the largest
            // component there positive.
            let (mut big, mut sign) = (0.0f64, 1.0);
            for d in &displacement {
                let size = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if size > big {
                    big = size;
                    let c = d
                        .iter()
                        .copied()
                        .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
                    sign = if c < 0.0 { -1.0 } else { 1.0 };
                }
            }
            let f = if big > 0.0 { sign / big } else { 1.0 };
            for d in displacement.iter_mut().chain(rotation.iter_mut()) {
                *d = d.map(|v| v * f);
            }
            Mode {
                frequency: (-1.0 / mu).sqrt() / (2.0 * std::f64::consts::PI),
                displacement,
                rotation,
            }
        })
        .collect();
    Ok(Modes {
        modes,
        iterations: ritz.iterations,
        converged: ritz.converged,
        settled: ritz.settled,
        complex: ritz.complex + ritz.wrong_sign,
    })
}

/// One element's mass: its first row, its slot (node `e` to `e + 1`) and the
/// translational and rotational 3 × 3 blocks, both already times `h/2`.
#[derive(Clone, Copy)]
struct ElementMass {
    row: usize,
    slot: usize,
    translation: [[f64; 3]; 3],
    rotation: [[f64; 3]; 3],
}

/// The mass matrix of the midpoint rule, applied element by element.
struct Mass {
    /// Every element with length (joints carry none).
    elements: Vec<ElementMass>,
    /// Each node's attitude (for its spin).
    attitude: Vec<[f64; 4]>,
    layout: crate::layout::Layout,
}

impl Mass {
    fn new(model: &Model, x: &[f64], inertia: &RodInertia) -> Mass {
        let layout = model.layout;
        let attitude: Vec<[f64; 4]> = (0..layout.nodes())
            .map(|i| {
                let o = layout.node_offset(i);
                [x[o + 3], x[o + 4], x[o + 5], x[o + 6]]
            })
            .collect();
        let mut elements = vec![];
        for e in 0..layout.elements {
            let h = model.rod.element_length(e);
            if model.rod.is_joint(e) || h == 0.0 {
                continue;
            }
            // Checked against the element count before: present.
            let Some(inertia) = inertia.element(model.rod.given_element(e)) else {
                continue;
            };
            let qbar = quat::normalised([
                0.5 * (attitude[e][0] + attitude[e + 1][0]),
                0.5 * (attitude[e][1] + attitude[e + 1][1]),
                0.5 * (attitude[e][2] + attitude[e + 1][2]),
                0.5 * (attitude[e][3] + attitude[e + 1][3]),
            ]);
            let t = quat::director(qbar, 2);
            let d = [quat::director(qbar, 0), quat::director(qbar, 1), t];
            let mut mt = [[0.0; 3]; 3];
            let mut mr = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    let id = if i == j { 1.0 } else { 0.0 };
                    mt[i][j] = 0.5
                        * h
                        * (inertia.mass_per_length * id
                            + inertia.added_mass_per_length * (id - t[i] * t[j]));
                    mr[i][j] = 0.5
                        * h
                        * (0..3)
                            .map(|k| inertia.rotary_per_length[k] * d[k][i] * d[k][j])
                            .sum::<f64>();
                }
            }
            elements.push(ElementMass {
                row: layout.element_row(e),
                slot: e,
                translation: mt,
                rotation: mr,
            });
        }
        Mass {
            elements,
            attitude,
            layout,
        }
    }

    /// `out = M v` (unscaled).
    fn apply(&self, v: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let layout = self.layout;
        let node = |i: usize| -> ([f64; 3], [f64; 3]) {
            let o = layout.node_offset(i);
            let dq = [v[o + 3], v[o + 4], v[o + 5], v[o + 6]];
            ([v[o], v[o + 1], v[o + 2]], spin(self.attitude[i], dq))
        };
        for m in &self.elements {
            let (ra, wa) = node(m.slot);
            let (rb, wb) = node(m.slot + 1);
            let (force, moment) = (m.row + rows::FORCE.start, m.row + rows::MOMENT.start);
            for i in 0..3 {
                for j in 0..3 {
                    out[force + i] += m.translation[i][j] * (ra[j] + rb[j]);
                    out[moment + i] += m.rotation[i][j] * (wa[j] + wb[j]);
                }
            }
        }
    }
}

/// The spin `2 vec(dq ⊗ conj(q)) / |q|²` of the attitude `q / |q|`.
fn spin(q: [f64; 4], dq: [f64; 4]) -> [f64; 3] {
    let p = quat::mul(dq, quat::conj(q));
    let q2: f64 = q.iter().map(|v| v * v).sum();
    [2.0 * p[1] / q2, 2.0 * p[2] / q2, 2.0 * p[3] / q2]
}
