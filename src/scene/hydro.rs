//! The sea state of a `hydro` effect turned into the Morison kernel's
//! parameters (`docs/theory.md` section 6): the dispersion relation, the linear or
//! tabulated current profile, the wave direction at angle `direction` to the
//! current, the phase of largest load, and how current and waves combine.

use super::error::{SceneError, show};
use super::read::Table;
use super::section::Fluids;
use rodcore::effects::{CurrentTable, CurrentTableError, Hydro, Superposition};
use std::f64::consts::{PI, TAU};

/// How the wavenumber follows from the period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dispersion {
    /// `ω² = g k tanh(k h)`.
    Full,
    /// The paper's deep-water wavelength `l = g T² / 2π`.
    Deep,
}

/// The phase of the wave at the horizontal origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// The phase (deg) of the largest horizontal load on a vertical cylinder at
    /// the still water line above the phase reference point (the origin, or the top
    /// with `phase_at = "top"`).
    Max,
    /// A given phase `chi` at the phase reference point (deg).
    Degrees(f64),
}

/// The breaking limit of a wave's steepness, `wave_height / wavelength`
/// (Michell's limit for deep water, 0.142).
pub const BREAKING_STEEPNESS: f64 = 1.0 / 7.0;

/// A sea state as the scene gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaState {
    /// Water depth `h` (m): the mudline lies this far below the still water line.
    pub water_depth: f64,
    /// Current speed at the still water line (m/s).
    pub current_surface: f64,
    /// Current speed at the mudline (m/s), linear in between.
    pub current_mudline: f64,
    /// A tabulated current profile (depths below the still water line), when
    /// the scene gives `current_table` instead of the linear profile.
    pub current_table: Option<CurrentTable>,
    /// How current and wave loads combine (`superposition`).
    pub superposition: Superposition,
    /// Unit horizontal direction of the current.
    pub current_direction: [f64; 2],
    /// Wave height `H` (m); 0: no waves.
    pub wave_height: f64,
    /// Wave period `T` (s); 1 when there are no waves and none is given.
    pub wave_period: f64,
    /// Angle of the wave direction to the current, about +Z (deg).
    pub direction: f64,
    /// The wave phase: given, or the phase of largest load.
    pub phase: Phase,
    /// Where the phase is given: above the origin, or above the top P0 (so that
    /// it moves with the platform).
    pub phase_at_top: bool,
    /// Morison drag coefficient `C_D` (dimensionless).
    pub drag_coefficient: f64,
    /// Morison inertia coefficient `C_M` (dimensionless).
    pub inertia_coefficient: f64,
    /// Hydrodynamic diameter (m); `None`: the pipe's outer diameter.
    pub diameter: Option<f64>,
    /// How the wavenumber follows from the period.
    pub dispersion: Dispersion,
}

/// The keys a `hydro` effect table accepts (`kind` included).
pub const KEYS: [&str; 16] = [
    "phase_at",
    "kind",
    "water_depth",
    "current_surface",
    "current_mudline",
    "current_table",
    "superposition",
    "current_direction",
    "wave_height",
    "wave_period",
    "direction",
    "phase",
    "drag_coefficient",
    "inertia_coefficient",
    "diameter",
    "dispersion",
];

impl SeaState {
    /// Reads a `hydro` effect table in `fluids` (their `still_water_z` turns a
    /// current table by `z` into depths, their `g` gives the wavelength). Waves
    /// steeper than the breaking limit, `wave_height / wavelength` above 1/7,
    /// are refused.
    pub fn read(t: &Table, fluids: &Fluids) -> Result<SeaState, SceneError> {
        let still_water_z = fluids.still_water_z;
        t.allow(&KEYS)?;
        let water_depth = t.required_positive("water_depth", "m")?;
        let current_surface = t.real("current_surface")?.unwrap_or(0.0);
        let current_mudline = t.real("current_mudline")?.unwrap_or(current_surface);
        let current_table = match t.table("current_table")? {
            None => None,
            Some(table) => {
                for linear in ["current_surface", "current_mudline"] {
                    if t.has(linear) {
                        return Err(SceneError::new(
                            t.path("current_table"),
                            format!(
                                "give a linear profile (current_surface, current_mudline) or current_table, not both ({linear} is given)"
                            ),
                        ));
                    }
                }
                Some(read_current_table(&table, still_water_z, water_depth)?)
            }
        };
        let superposition = match t.string("superposition")? {
            None | Some("summed_velocity") => Superposition::SummedVelocity,
            Some("separate_loads") => Superposition::SeparateLoads,
            Some(other) => {
                return Err(SceneError::new(
                    t.path("superposition"),
                    format!(
                        "\"{other}\" is not a superposition: expected summed_velocity (the default: one drag term on current plus wave velocity) or separate_loads (the paper's Eq. 37)"
                    ),
                ));
            }
        };
        let current_direction = match t.array::<3>("current_direction")? {
            None => [1.0, 0.0],
            Some(c) => {
                let n = c[0].hypot(c[1]);
                if c[2] != 0.0 || n == 0.0 {
                    return Err(SceneError::new(
                        t.path("current_direction"),
                        format!(
                            "[{}, {}, {}] must be a nonzero horizontal vector (z component 0)",
                            show(c[0]),
                            show(c[1]),
                            show(c[2])
                        ),
                    ));
                }
                [c[0] / n, c[1] / n]
            }
        };
        let wave_height = t.non_negative("wave_height", "m")?.unwrap_or(0.0);
        let wave_period = match t.positive("wave_period", "s")? {
            Some(p) => p,
            None if wave_height > 0.0 => {
                return Err(SceneError::new(
                    t.path("wave_period"),
                    "missing: waves (wave_height > 0) need a wave_period (s)",
                ));
            }
            None => 1.0,
        };
        let direction = t.real("direction")?.unwrap_or(0.0);
        let phase = match t.value("phase") {
            None => Phase::Max,
            Some(toml::Value::String(s)) if s == "max" => Phase::Max,
            Some(toml::Value::String(s)) => {
                return Err(SceneError::new(
                    t.path("phase"),
                    format!("\"{s}\" is not a phase: give a number (deg) or \"max\""),
                ));
            }
            Some(v) => Phase::Degrees(super::read::number(&t.path("phase"), v)?),
        };
        let phase_at_top = match t.string("phase_at")? {
            None | Some("origin") => false,
            Some("top") => true,
            Some(other) => {
                return Err(SceneError::new(
                    t.path("phase_at"),
                    format!("\"{other}\" is not a phase reference: expected origin or top"),
                ));
            }
        };
        let drag_coefficient = t.non_negative("drag_coefficient", "-")?.unwrap_or(1.2);
        let inertia_coefficient = t.non_negative("inertia_coefficient", "-")?.unwrap_or(2.0);
        let diameter = t.positive("diameter", "m")?;
        let dispersion = match t.string("dispersion")? {
            None | Some("full") => Dispersion::Full,
            Some("deep") => Dispersion::Deep,
            Some(other) => {
                return Err(SceneError::new(
                    t.path("dispersion"),
                    format!("\"{other}\" is not a dispersion relation: expected full or deep"),
                ));
            }
        };
        let state = SeaState {
            water_depth,
            current_surface,
            current_mudline,
            current_table,
            superposition,
            current_direction,
            wave_height,
            wave_period,
            direction,
            phase,
            phase_at_top,
            drag_coefficient,
            inertia_coefficient,
            diameter,
            dispersion,
        };
        if wave_height > 0.0 {
            let wavelength = TAU / state.wavenumber(fluids.g);
            if wave_height > BREAKING_STEEPNESS * wavelength {
                return Err(SceneError::new(
                    t.path("wave_height"),
                    format!(
                        "{} m is steeper than a wave can be: wave_height / wavelength = {:.3} for the wavelength {:.2} m of wave_period {} s in water_depth {} m ({} dispersion); waves break above 1/7, here above wave_height {:.2} m",
                        show(wave_height),
                        wave_height / wavelength,
                        wavelength,
                        show(wave_period),
                        show(water_depth),
                        match dispersion {
                            Dispersion::Full => "full",
                            Dispersion::Deep => "deep-water",
                        },
                        BREAKING_STEEPNESS * wavelength
                    ),
                ));
            }
        }
        Ok(state)
    }

    /// Wavenumber (1/m).
    pub fn wavenumber(&self, g: f64) -> f64 {
        let omega = TAU / self.wave_period;
        let deep = omega * omega / g;
        match self.dispersion {
            Dispersion::Deep => deep,
            Dispersion::Full => dispersion(omega, g, self.water_depth),
        }
    }

    /// Unit horizontal wave direction: the current's turned by `direction`.
    pub fn wave_direction(&self) -> [f64; 2] {
        let (s, c) = self.direction.to_radians().sin_cos();
        let [cx, cy] = self.current_direction;
        [c * cx - s * cy, s * cx + c * cy]
    }

    /// The kernel parameters for hydrodynamic diameter `diameter`, with the top
    /// P0 at horizontal position `top` (used when the phase is given there).
    pub fn hydro(&self, fluids: &Fluids, diameter: f64, top: [f64; 2]) -> Hydro {
        let k = self.wavenumber(fluids.g);
        let wave_direction = self.wave_direction();
        let phase = match self.phase {
            Phase::Degrees(p) => p.to_radians(),
            Phase::Max => self.phase_of_max(fluids, diameter),
        };
        // chi = k (b . x) + phi0 takes the given phase at the reference point.
        let phase = if self.phase_at_top {
            phase - k * (wave_direction[0] * top[0] + wave_direction[1] * top[1])
        } else {
            phase
        };
        Hydro {
            rho: fluids.sea_density,
            drag_coefficient: self.drag_coefficient,
            inertia_coefficient: self.inertia_coefficient,
            diameter,
            current_surface: self.current_surface,
            current_mudline: self.current_mudline,
            current_table: self.current_table.clone(),
            superposition: self.superposition,
            current_direction: [self.current_direction[0], self.current_direction[1], 0.0],
            depth: self.water_depth,
            still_water_z: fluids.still_water_z,
            wave_height: self.wave_height,
            wave_period: self.wave_period,
            wavenumber: k,
            wave_direction,
            phase,
        }
    }

    /// The horizontal Morison load per length (N/m) on a vertical cylinder at
    /// the still water line above the origin, at wave phase `chi` (rad).
    pub fn surface_load(&self, fluids: &Fluids, diameter: f64, chi: f64) -> f64 {
        let omega = TAU / self.wave_period;
        let uw = 0.5 * omega * self.wave_height;
        let aw = 0.5 * omega * omega * self.wave_height;
        let b = self.wave_direction();
        let c = self.current_direction;
        let vc = self.surface_current();
        let uc = [vc * c[0], vc * c[1]];
        let uwv = [uw * chi.cos() * b[0], uw * chi.cos() * b[1]];
        let a = [aw * chi.sin() * b[0], aw * chi.sin() * b[1]];
        let rho = fluids.sea_density;
        let drag = |u: [f64; 2]| {
            let k = 0.5 * rho * self.drag_coefficient * diameter * u[0].hypot(u[1]);
            [k * u[0], k * u[1]]
        };
        let f = match self.superposition {
            Superposition::SummedVelocity => drag([uc[0] + uwv[0], uc[1] + uwv[1]]),
            Superposition::SeparateLoads => {
                let (fc, fw) = (drag(uc), drag(uwv));
                [fc[0] + fw[0], fc[1] + fw[1]]
            }
        };
        let inertia = rho * self.inertia_coefficient * PI * diameter * diameter / 4.0;
        (f[0] + inertia * a[0]).hypot(f[1] + inertia * a[1])
    }

    /// The current speed at the still water line (m/s).
    pub fn surface_current(&self) -> f64 {
        match &self.current_table {
            Some(t) => t.speed(0.0),
            None => self.current_surface,
        }
    }

    /// The current speed at the mudline (m/s).
    pub fn mudline_current(&self) -> f64 {
        match &self.current_table {
            Some(t) => t.speed(self.water_depth),
            None => self.current_mudline,
        }
    }

    /// The phase offset (rad) whose surface load above the origin is largest, on a
    /// grid of 0.1 deg (ties: the smallest phase).
    pub fn phase_of_max(&self, fluids: &Fluids, diameter: f64) -> f64 {
        if self.wave_height == 0.0 {
            return 0.0;
        }
        let mut best = (f64::NEG_INFINITY, 0.0);
        for i in 0..3600 {
            let chi = (i as f64 * 0.1).to_radians();
            let f = self.surface_load(fluids, diameter, chi);
            if f > best.0 + 1e-12 * f.abs() {
                best = (f, chi);
            }
        }
        best.1
    }
}

/// Reads `current_table = { depth = [...], speed = [...] }` (depths below the
/// still water line, m) or `{ z = [...], speed = [...] }` (absolute z, m): at
/// least two points, finite, strictly monotone (either way), covering the water
/// column from the still water line (depth 0) to the mudline (`water_depth`).
fn read_current_table(
    t: &Table,
    still_water_z: f64,
    water_depth: f64,
) -> Result<CurrentTable, SceneError> {
    t.allow(&["depth", "z", "speed"])?;
    let (axis, depths) = match (t.value("depth"), t.value("z")) {
        (Some(_), Some(_)) => {
            return Err(SceneError::new(
                t.path("z"),
                "give depth (m below the still water line) or z (m), not both",
            ));
        }
        (Some(v), None) => ("depth", numbers(&t.path("depth"), v)?),
        (None, Some(v)) => (
            "z",
            numbers(&t.path("z"), v)?
                .into_iter()
                .map(|z| still_water_z - z)
                .collect(),
        ),
        (None, None) => {
            return Err(SceneError::new(
                t.path("depth"),
                "missing: a current table needs depth (m below the still water line) or z (m), and speed (m/s)",
            ));
        }
    };
    let speeds = match t.value("speed") {
        Some(v) => numbers(&t.path("speed"), v)?,
        None => {
            return Err(SceneError::new(
                t.path("speed"),
                "missing (m/s, one per depth)",
            ));
        }
    };
    // Either order is a profile; the table itself runs downward.
    let (mut depths, mut speeds) = (depths, speeds);
    if depths.len() >= 2 && depths[0] > depths[depths.len() - 1] {
        depths.reverse();
        speeds.reverse();
    }
    let key = t.path(axis);
    let table = CurrentTable::new(depths, speeds).map_err(|e| {
        let rule = match e {
            CurrentTableError::NotIncreasing { .. } => {
                format!("{e} (the {axis} values must be strictly monotone, downward or upward)")
            }
            _ => e.to_string(),
        };
        SceneError::new(key.clone(), rule)
    })?;
    let (top, bottom) = (table.depths()[0], table.depths()[table.depths().len() - 1]);
    if top > 0.0 || bottom < water_depth {
        return Err(SceneError::new(
            key,
            format!(
                "the table spans depths {} to {} m; it must cover the water column from the still water line (depth 0) to the mudline (depth {} m)",
                show(top),
                show(bottom),
                show(water_depth)
            ),
        ));
    }
    Ok(table)
}

/// An array of numbers (integers accepted, each finite).
fn numbers(key: &str, v: &toml::Value) -> Result<Vec<f64>, SceneError> {
    let toml::Value::Array(items) = v else {
        return Err(SceneError::new(
            key,
            format!(
                "expected an array of numbers, found {}",
                super::read::kind(v)
            ),
        ));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| super::read::number(&format!("{key}.{i}"), item))
        .collect()
}

/// Solves `ω² = g k tanh(k h)` for `k` by Newton from the deep-water value.
pub fn dispersion(omega: f64, g: f64, depth: f64) -> f64 {
    let mut k = (omega * omega / g).max(omega / (g * depth).sqrt());
    for _ in 0..100 {
        let t = (k * depth).tanh();
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispersion_limits() {
        let g = 9.81;
        let omega = TAU / 10.0;
        // Deep water: k -> ω²/g.
        let k = dispersion(omega, g, 5000.0);
        assert!((k - omega * omega / g).abs() < 1e-12 * k);
        // Shallow water: k -> ω / sqrt(g h).
        let k = dispersion(omega, g, 1.0);
        assert!((k - omega / (g * 1.0f64).sqrt()).abs() < 0.01 * k);
        // The relation itself.
        let h = 40.0;
        let k = dispersion(omega, g, h);
        assert!((g * k * (k * h).tanh() - omega * omega).abs() < 1e-12);
    }
}
