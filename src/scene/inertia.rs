//! The inertia of a scene's rod for its natural frequencies
//! ([`rodcore::modes`]), element by element, from what the scene says of it
//! (`docs/scene.md`, "Inertia"). SI units: kg/m, kg m.
//!
//! - Mass per length: a pipe section's wall `ρ_s S` and its contents `ρ_i
//!   A_i` below the internal fluid's level, judged on the reference line as
//!   the weight judges them (`Pipe::mass_between`), so that the mass is the
//!   one whose weight the static state carries. A section given by its
//!   stiffnesses has no mass: a weight effect is not read as one (it may be
//!   buoyed, or not the rod's).
//! - Rotary inertia: a pipe's wall, `ρ_s IA`, `ρ_s IA`, `ρ_s IZ`
//!   (`Pipe::rotary_per_length`); none for a section of stiffnesses.
//! - Added mass: with a `hydro` effect, `(C_M - 1) ρ_w π D² / 4` normal to
//!   the tangent, `C_M` its `inertia_coefficient`, `D` its `diameter` or the
//!   pipe's outer diameter, `ρ_w` the sea density, times the fraction of the
//!   element below the still water line at the equilibrium (the Morison load
//!   acts on the rod where it is). Without a `hydro` effect, none.
//!
//! Each value given explicitly ([`Given`]) replaces the scene's along the
//! whole rod.

use super::Scene;
use super::read::Table;
use super::section::fraction_below;
use rodcore::modes::{Inertia, RodInertia};
use rodcore::solution::NodeResult;
use std::f64::consts::PI;
use std::fmt;

/// Values given explicitly, each the same along the rod; `None`: the scene's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Given {
    /// Mass per length, the contents included (kg/m).
    pub mass_per_length: Option<f64>,
    /// Added mass per length, normal to the tangent (kg/m).
    pub added_mass_per_length: Option<f64>,
    /// Rotary inertia per length about d1, d2, d3 (kg m).
    pub rotary_per_length: Option<[f64; 3]>,
}

/// Where one part of the inertia came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Given explicitly.
    Given,
    /// Derived from the scene (a pipe section, `[fluids]`, a `hydro` effect).
    Scene,
    /// Neither: zero.
    None,
}

impl Source {
    /// `"given"`, `"scene"` or `"none"` (the JSON's words).
    pub fn name(self) -> &'static str {
        match self {
            Source::Given => "given",
            Source::Scene => "scene",
            Source::None => "none",
        }
    }
}

/// The inertia of every element (in the order given to the rod), and the
/// source of each part.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementInertias {
    /// One per element, from P0.
    pub elements: Vec<Inertia>,
    /// Arc lengths of each element's ends (m).
    pub s: Vec<[f64; 2]>,
    /// Where the mass per length came from.
    pub mass_source: Source,
    /// Where the added mass came from.
    pub added_mass_source: Source,
    /// Where the rotary inertia came from.
    pub rotary_source: Source,
}

impl ElementInertias {
    /// For [`rodcore::solution::Solution::modes`].
    pub fn rod_inertia(&self) -> RodInertia {
        RodInertia::per_element(self.elements.clone())
    }
}

/// Why the scene's inertia cannot be derived.
#[derive(Clone, Debug, PartialEq)]
pub enum InertiaError {
    /// An element's section is given by its stiffnesses and no mass per
    /// length was given.
    NoMass {
        /// The element (from P0).
        element: usize,
        /// Where it starts (m).
        s: f64,
    },
    /// The `hydro` effect's `inertia_coefficient` is below 1: the added mass
    /// `(C_M - 1) ρ_w π D² / 4` would be negative.
    InertiaCoefficient {
        /// The coefficient.
        value: f64,
    },
    /// The equilibrium's nodes are not the rod's.
    Nodes {
        /// The nodes given.
        got: usize,
        /// The rod's nodes.
        expected: usize,
    },
}

impl fmt::Display for InertiaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InertiaError::NoMass { element, s } => write!(
                f,
                "no mass per length for element {element} (from s = {s} m): its section is \
                 given by stiffnesses, which carry no mass (a weight effect is not read as one: \
                 it may be buoyed); give the mass per length (kg/m, the contents included), or \
                 make the section a pipe (outer_diameter, inner_diameter, density)"
            ),
            InertiaError::InertiaCoefficient { value } => write!(
                f,
                "the hydro effect's inertia_coefficient = {value}: the added mass (C_M - 1) \
                 rho_w pi D^2 / 4 needs C_M of at least 1; give the added mass per length (kg/m)"
            ),
            InertiaError::Nodes { got, expected } => {
                write!(f, "{got} equilibrium nodes for a rod of {expected}")
            }
        }
    }
}

impl std::error::Error for InertiaError {}

impl Scene {
    /// Whether every element has a mass per length: `given`'s, or its
    /// section's as a pipe (before a solve).
    pub fn has_mass(&self, given: &Given) -> Result<(), InertiaError> {
        if given.mass_per_length.is_some() {
            return Ok(());
        }
        let node_s = self.rod.node_s();
        for e in self.rod.element_slots() {
            let element = self.rod.given_element(e);
            if self.sections.get(element).and_then(|s| s.pipe()).is_none() {
                return Err(InertiaError::NoMass {
                    element,
                    s: node_s[e],
                });
            }
        }
        Ok(())
    }

    /// The inertia of every element about the equilibrium `nodes` (the
    /// solution's, one per node of the rod), the scene's where `given` has
    /// none (module docs).
    pub fn inertia(
        &self,
        nodes: &[NodeResult],
        given: &Given,
    ) -> Result<ElementInertias, InertiaError> {
        let rod = &self.rod;
        if nodes.len() != rod.elements() + 1 {
            return Err(InertiaError::Nodes {
                got: nodes.len(),
                expected: rod.elements() + 1,
            });
        }
        // The reference line the weight judges the contents' level on.
        let (z0, tz) = match &self.source {
            toml::Value::Table(t) => super::reference_line(&Table::root(t)),
            _ => None,
        }
        .unwrap_or((0.0, 1.0));
        let fluids = self.fluids;
        let added = match (&self.sea, given.added_mass_per_length) {
            (Some(sea), None) => {
                if sea.inertia_coefficient < 1.0 {
                    return Err(InertiaError::InertiaCoefficient {
                        value: sea.inertia_coefficient,
                    });
                }
                Some(sea)
            }
            _ => None,
        };
        let mut elements = vec![];
        let mut spans = vec![];
        for e in rod.element_slots() {
            let given_element = rod.given_element(e);
            let (sa, sb) = (nodes[e].s, nodes[e + 1].s);
            let pipe = self.sections.get(given_element).and_then(|s| s.pipe());
            let mass_per_length = match (given.mass_per_length, pipe) {
                (Some(m), _) => m,
                (None, Some(p)) => {
                    let (za, zb) = (z0 + tz * sa, z0 + tz * sb);
                    match fluids {
                        Some(fl) => p.mass_between(&fl, za, zb),
                        None => p.density * p.wall_area(),
                    }
                }
                (None, None) => {
                    return Err(InertiaError::NoMass {
                        element: given_element,
                        s: sa,
                    });
                }
            };
            let rotary_per_length = match (given.rotary_per_length, pipe) {
                (Some(r), _) => r,
                (None, Some(p)) => p.rotary_per_length(),
                (None, None) => [0.0; 3],
            };
            let added_mass_per_length = match (given.added_mass_per_length, added) {
                (Some(a), _) => a,
                (None, Some(sea)) => {
                    // The hydro effect was read with every element's
                    // diameter present (its own or the pipe's).
                    let d = sea
                        .diameter
                        .or(pipe.map(|p| p.outer_diameter))
                        .unwrap_or(0.0);
                    let fl = fluids.unwrap_or_default();
                    let wet = fraction_below(fl.still_water_z, nodes[e].r[2], nodes[e + 1].r[2]);
                    (sea.inertia_coefficient - 1.0) * fl.sea_density * PI * d * d / 4.0 * wet
                }
                (None, None) => 0.0,
            };
            elements.push(Inertia {
                mass_per_length,
                added_mass_per_length,
                rotary_per_length,
            });
            spans.push([sa, sb]);
        }
        let source = |given: bool, scene: bool| match (given, scene) {
            (true, _) => Source::Given,
            (false, true) => Source::Scene,
            (false, false) => Source::None,
        };
        Ok(ElementInertias {
            elements,
            s: spans,
            mass_source: source(given.mass_per_length.is_some(), true),
            added_mass_source: source(given.added_mass_per_length.is_some(), added.is_some()),
            rotary_source: source(
                given.rotary_per_length.is_some(),
                self.sections.iter().any(|s| s.pipe().is_some()),
            ),
        })
    }
}
