//! Sections: given stiffnesses, or a pipe whose geometry and material give the
//! stiffnesses, the areas, the weights and the stresses (`docs/theory.md` sections 6
//! and 7). SI units: m, Pa, kg/m³, N.

use super::error::{SceneError, show};
use super::read::Table;
use rodcore::rod::Section;
use std::f64::consts::PI;

/// A circular steel (or any isotropic) tube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pipe {
    /// Outer and inner diameters (m).
    pub outer_diameter: f64,
    /// Inner diameter (m), 0 for a solid bar.
    pub inner_diameter: f64,
    /// Young's and shear moduli (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus `G` (Pa).
    pub shear_modulus: f64,
    /// Density of the wall material (kg/m³).
    pub density: f64,
}

impl Pipe {
    /// Wall area `S` (m²).
    pub fn wall_area(&self) -> f64 {
        0.25 * PI * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
    }
    /// Area enclosed by the outer and by the inner surface (m²).
    pub fn outer_area(&self) -> f64 {
        0.25 * PI * self.outer_diameter.powi(2)
    }
    /// Area enclosed by the inner surface, `A_i` (m²).
    pub fn inner_area(&self) -> f64 {
        0.25 * PI * self.inner_diameter.powi(2)
    }
    /// Area moment `IA` (m⁴).
    pub fn area_moment(&self) -> f64 {
        PI / 64.0 * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4))
    }
    /// Polar moment `IZ = 2 IA` (m⁴).
    pub fn polar_moment(&self) -> f64 {
        2.0 * self.area_moment()
    }
    /// The stiffnesses `A = B = E IA` and `C = G IZ` (N m²).
    pub fn section(&self) -> Section {
        Section::isotropic(
            self.youngs_modulus * self.area_moment(),
            self.shear_modulus * self.polar_moment(),
        )
    }
    /// Axial stiffness `E S` (N).
    pub fn axial_stiffness(&self) -> f64 {
        self.youngs_modulus * self.wall_area()
    }
    /// Buoyed weight per length (N/m, positive downward) of pipe below both
    /// the still water line and the internal fluid's level: `g (ρ_s S + ρ_i A_i -
    /// ρ_o A_o)`.
    pub fn buoyed_weight(&self, fluids: &Fluids) -> f64 {
        fluids.g
            * (self.density * self.wall_area() + fluids.internal_density * self.inner_area()
                - fluids.sea_density * self.outer_area())
    }
    /// Weight per length (N/m, positive downward) of a straight piece of pipe
    /// from height `za` to height `zb` (m), averaged over its length exactly:
    /// `g (ρ_s S + ρ_i A_i f_i - ρ_o A_o f_o)`, with `f_i` and `f_o` the
    /// fractions of the piece below the internal fluid's level and below the
    /// still water line. A horizontal piece at a level counts as below it (as
    /// the Morison load counts depth 0 as wet).
    pub fn weight_between(&self, fluids: &Fluids, za: f64, zb: f64) -> f64 {
        fluids.g
            * (self.mass_between(fluids, za, zb)
                - fluids.sea_density
                    * self.outer_area()
                    * fraction_below(fluids.still_water_z, za, zb))
    }
    /// Mass per length (kg/m) of the same piece as [`Pipe::weight_between`]:
    /// the wall and the contents below the internal fluid's level, `ρ_s S +
    /// ρ_i A_i f_i` (the mass whose weight that is, less the buoyancy).
    pub fn mass_between(&self, fluids: &Fluids, za: f64, zb: f64) -> f64 {
        self.density * self.wall_area()
            + fluids.internal_density
                * self.inner_area()
                * fraction_below(fluids.internal_level_z, za, zb)
    }
    /// Rotary inertia per length of the wall about d1, d2 and d3 (kg m):
    /// `ρ_s IA`, `ρ_s IA`, `ρ_s IZ`. The contents are not counted: a fluid
    /// need not turn with the section.
    pub fn rotary_per_length(&self) -> [f64; 3] {
        let ia = self.density * self.area_moment();
        [ia, ia, self.density * self.polar_moment()]
    }
}

/// The fraction of the straight piece from height `za` to `zb` that lies at or
/// below `level`.
pub(crate) fn fraction_below(level: f64, za: f64, zb: f64) -> f64 {
    let (lo, hi) = (za.min(zb), za.max(zb));
    if hi > lo {
        ((level - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else if lo <= level {
        1.0
    } else {
        0.0
    }
}

/// The section of one segment (or of the whole rod).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SectionInput {
    /// Stiffnesses given directly (N m²).
    Stiffness(Section),
    /// A pipe, whose geometry and material give the stiffnesses.
    Pipe(Pipe),
}

impl SectionInput {
    /// The stiffnesses of the section (N m²).
    pub fn section(&self) -> Section {
        match self {
            SectionInput::Stiffness(s) => *s,
            SectionInput::Pipe(p) => p.section(),
        }
    }
    /// The pipe, when the section is one.
    pub fn pipe(&self) -> Option<Pipe> {
        match self {
            SectionInput::Pipe(p) => Some(*p),
            SectionInput::Stiffness(_) => None,
        }
    }
}

const STIFFNESS_KEYS: [&str; 4] = [
    "bending_stiffness",
    "bending_stiffness_1",
    "bending_stiffness_2",
    "torsional_stiffness",
];
const PIPE_KEYS: [&str; 6] = [
    "outer_diameter",
    "inner_diameter",
    "youngs_modulus",
    "shear_modulus",
    "poisson_ratio",
    "density",
];

/// Reads a `[section]` table: stiffnesses or a pipe, never a mixture.
pub fn read(t: &Table) -> Result<SectionInput, SceneError> {
    let mut allowed: Vec<&str> = STIFFNESS_KEYS.to_vec();
    allowed.extend(PIPE_KEYS);
    t.allow(&allowed)?;
    let stiff = STIFFNESS_KEYS.iter().find(|k| t.has(k));
    let pipe = PIPE_KEYS.iter().find(|k| t.has(k));
    match (stiff, pipe) {
        (Some(a), Some(b)) => Err(SceneError::new(
            t.path(b),
            format!("a section is either stiffnesses or a pipe; `{a}` and `{b}` were both given"),
        )),
        (None, None) => Err(SceneError::new(
            t.key.clone(),
            "empty section: give bending_stiffness and torsional_stiffness, or a pipe \
             (outer_diameter, inner_diameter, youngs_modulus, shear_modulus or poisson_ratio, \
             density)",
        )),
        (Some(_), None) => {
            let c = t.required_positive("torsional_stiffness", "N m^2")?;
            let (a, b) = match t.positive("bending_stiffness", "N m^2")? {
                Some(a) => {
                    for k in ["bending_stiffness_1", "bending_stiffness_2"] {
                        if t.has(k) {
                            return Err(SceneError::new(
                                t.path(k),
                                "give either bending_stiffness (A = B) or bending_stiffness_1 \
                                 and bending_stiffness_2, not both",
                            ));
                        }
                    }
                    (a, a)
                }
                None => (
                    t.required_positive("bending_stiffness_1", "N m^2")?,
                    t.required_positive("bending_stiffness_2", "N m^2")?,
                ),
            };
            Ok(SectionInput::Stiffness(Section { a, b, c }))
        }
        (None, Some(_)) => {
            let outer_diameter = t.required_positive("outer_diameter", "m")?;
            let inner_diameter = t.non_negative("inner_diameter", "m")?.unwrap_or(0.0);
            if inner_diameter >= outer_diameter {
                return Err(SceneError::new(
                    t.path("inner_diameter"),
                    format!(
                        "{} must be smaller than outer_diameter {} (m)",
                        show(inner_diameter),
                        show(outer_diameter)
                    ),
                ));
            }
            let youngs_modulus = t.required_positive("youngs_modulus", "Pa")?;
            let shear_modulus = match (t.positive("shear_modulus", "Pa")?, t.real("poisson_ratio")?)
            {
                (Some(_), Some(_)) => {
                    return Err(SceneError::new(
                        t.path("poisson_ratio"),
                        "give shear_modulus or poisson_ratio, not both",
                    ));
                }
                (Some(g), None) => g,
                (None, Some(nu)) => {
                    if !(nu > -1.0 && nu < 0.5) {
                        return Err(SceneError::new(
                            t.path("poisson_ratio"),
                            format!("{} must lie in (-1, 0.5)", show(nu)),
                        ));
                    }
                    youngs_modulus / (2.0 * (1.0 + nu))
                }
                (None, None) => {
                    return Err(SceneError::new(
                        t.path("shear_modulus"),
                        "missing: a pipe needs shear_modulus (Pa) or poisson_ratio",
                    ));
                }
            };
            let density = t.required_positive("density", "kg/m^3")?;
            Ok(SectionInput::Pipe(Pipe {
                outer_diameter,
                inner_diameter,
                youngs_modulus,
                shear_modulus,
                density,
            }))
        }
    }
}

/// The water in and around a pipe (`[fluids]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluids {
    /// Gravity (m/s²).
    pub g: f64,
    /// Sea water and internal fluid densities (kg/m³).
    pub sea_density: f64,
    /// Density of the internal fluid (kg/m³).
    pub internal_density: f64,
    /// z of the still water line (m).
    pub still_water_z: f64,
    /// z of the internal fluid's free surface (m) and the pressure applied there
    /// (Pa).
    pub internal_level_z: f64,
    /// Pressure at the internal fluid's free surface (Pa).
    pub internal_surface_pressure: f64,
}

impl Default for Fluids {
    fn default() -> Self {
        Fluids {
            g: 9.81,
            sea_density: 1025.0,
            internal_density: 1025.0,
            still_water_z: 0.0,
            internal_level_z: 0.0,
            internal_surface_pressure: 0.0,
        }
    }
}

impl Fluids {
    /// Reads a `[fluids]` table; absent keys take the defaults of `docs/scene.md`.
    pub fn read(t: &Table) -> Result<Fluids, SceneError> {
        t.allow(&[
            "g",
            "sea_density",
            "internal_density",
            "still_water_z",
            "internal_level_z",
            "internal_surface_pressure",
        ])?;
        let d = Fluids::default();
        let g = t.positive("g", "m/s^2")?.unwrap_or(d.g);
        let sea_density = t
            .non_negative("sea_density", "kg/m^3")?
            .unwrap_or(d.sea_density);
        let internal_density = t
            .non_negative("internal_density", "kg/m^3")?
            .unwrap_or(sea_density);
        let still_water_z = t.real("still_water_z")?.unwrap_or(0.0);
        Ok(Fluids {
            g,
            sea_density,
            internal_density,
            still_water_z,
            internal_level_z: t.real("internal_level_z")?.unwrap_or(still_water_z),
            internal_surface_pressure: t
                .non_negative("internal_surface_pressure", "Pa")?
                .unwrap_or(0.0),
        })
    }

    /// External and internal pressure at height `z` (Pa, gauge).
    pub fn pressures(&self, z: f64) -> (f64, f64) {
        let outer = self.sea_density * self.g * (self.still_water_z - z).max(0.0);
        let inner = self.internal_surface_pressure
            + self.internal_density * self.g * (self.internal_level_z - z).max(0.0);
        (outer, inner)
    }
}

/// Stresses at one node of a pipe (Pa) and the tensions they use (N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stress {
    /// Effective tension (the solver's axial force `n · d3`).
    pub effective_tension: f64,
    /// True wall tension: effective + p_i A_i - p_o A_o.
    pub true_tension: f64,
    /// `docs/theory.md` section 7's corrected Eq. 39 with the true wall tension.
    pub mises: f64,
    /// Triaxial von Mises with Lamé hoop and radial stresses (where pressures
    /// are given).
    pub mises_triaxial: Option<f64>,
}

/// The stresses of `pipe` under body force `f` (N) and body moment `m` (N m) at
/// pressures `(p_out, p_in)` (Pa), when known.
pub fn stress(pipe: &Pipe, f: [f64; 3], m: [f64; 3], pressures: Option<(f64, f64)>) -> Stress {
    let s = pipe.wall_area();
    let ia = pipe.area_moment();
    let iz = pipe.polar_moment();
    let d_o = pipe.outer_diameter;
    let (po, pi) = pressures.unwrap_or((0.0, 0.0));
    let effective = f[2];
    let true_tension = effective + pi * pipe.inner_area() - po * pipe.outer_area();
    let shear = f[0].hypot(f[1]);
    let bending = m[0].hypot(m[1]);
    // Eq. 39 with |F3| so that compression does not lower the stress; the
    // transverse shear is V / S (a thin tube's peak is 2 V / S).
    let axial = true_tension.abs() / s + d_o * bending / (2.0 * ia);
    let mises =
        (axial.powi(2) + 3.0 * (shear / s).powi(2) + 3.0 * (m[2] * d_o / (2.0 * iz)).powi(2))
            .sqrt();
    let mises_triaxial = pressures.map(|(po, pi)| {
        let (ro, ri) = (0.5 * d_o, 0.5 * pipe.inner_diameter);
        let mut worst = 0.0f64;
        for r in [ro, ri.max(1e-12)] {
            // Lamé: thick-walled cylinder under p_i and p_o.
            let a = (pi * ri * ri - po * ro * ro) / (ro * ro - ri * ri);
            let b = (pi - po) * ri * ri * ro * ro / ((ro * ro - ri * ri) * r * r);
            let (hoop, radial) = (a + b, a - b);
            let tau = m[2] * r / iz + shear / s;
            for sign in [1.0, -1.0] {
                let sz = true_tension / s + sign * bending * r / ia;
                let vm = (0.5
                    * ((sz - hoop).powi(2) + (hoop - radial).powi(2) + (radial - sz).powi(2))
                    + 3.0 * tau * tau)
                    .sqrt();
                worst = worst.max(vm);
            }
        }
        worst
    });
    Stress {
        effective_tension: effective,
        true_tension,
        mises,
        mises_triaxial,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_tension_is_uniaxial() {
        let p = Pipe {
            outer_diameter: 0.2,
            inner_diameter: 0.15,
            youngs_modulus: 2e11,
            shear_modulus: 8e10,
            density: 7850.0,
        };
        let st = stress(&p, [0.0, 0.0, 1e5], [0.0; 3], Some((0.0, 0.0)));
        let sigma = 1e5 / p.wall_area();
        assert!((st.mises - sigma).abs() < 1e-9 * sigma);
        assert!((st.mises_triaxial.unwrap() - sigma).abs() < 1e-9 * sigma);
        // Compression is as bad as tension.
        let c = stress(&p, [0.0, 0.0, -1e5], [0.0; 3], None);
        assert!((c.mises - sigma).abs() < 1e-9 * sigma);
    }
}
