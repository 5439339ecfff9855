//! Distributed and point effects (`docs/theory.md` section 6). Each effect maps to its
//! own element kernel; a problem carries only the effects it names, so an absent
//! effect is never evaluated.

use crate::ends::LoadFrame;
use crate::kernel::{EffectSpec, ElementTerm};

/// How the current and the waves make one load (`docs/theory.md` section 6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Superposition {
    /// One Morison drag term on the summed velocity, `|u_n| u_n` with
    /// `u = u_current + u_wave`: drag is quadratic, so this is the load.
    #[default]
    SummedVelocity,
    /// The paper's Eq. 37: the current force and the wave load computed
    /// separately and added, `|u_c,n| u_c,n + |u_w,n| u_w,n` (plus the wave
    /// inertia). For collinear velocities of one sign it drops the cross term
    /// `2 u_c u_w` of `(u_c + u_w)²`; offered only to reproduce the paper.
    SeparateLoads,
}

/// A tabulated current profile: speed (m/s) at depths below the still water
/// line (m), linearly interpolated, constant beyond the first and last depth.
///
/// The Morison kernels take a linear profile `speed = vm + (vd - vm) d / depth`;
/// a table is fed to them as the linear piece of the interval that holds the
/// element's midpoint depth in the current state ([`CurrentTable::linearise`]),
/// so the Jacobian is exact inside an interval and one-sided at its kinks.
#[derive(Clone, Debug, PartialEq)]
pub struct CurrentTable {
    depths: Vec<f64>,
    speeds: Vec<f64>,
    /// `(c0, c1)` of each interval's piece, `pieces[j - 1]` between points
    /// `j - 1` and `j`: computed once here, not at every element of every
    /// evaluation (a division each time). The same operations, so the same
    /// bits as computing them on the spot.
    pieces: Vec<(f64, f64)>,
}

/// Why a current table was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum CurrentTableError {
    /// Fewer than two points, or depths and speeds of different lengths.
    Points {
        /// Number of depths given.
        depths: usize,
        /// Number of speeds given.
        speeds: usize,
    },
    /// A depth or speed that is not finite.
    NonFinite {
        /// Index of the offending point.
        index: usize,
        /// Its depth below the still water line (m).
        depth: f64,
        /// Its speed (m/s).
        speed: f64,
    },
    /// Depths not strictly increasing at `index`.
    NotIncreasing {
        /// Index of the point whose depth does not exceed the one before it.
        index: usize,
        /// Depth of the point before it (m).
        previous: f64,
        /// Depth of the point at `index` (m).
        depth: f64,
    },
}

impl std::fmt::Display for CurrentTableError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CurrentTableError::Points { depths, speeds } => write!(
                f,
                "{depths} depths and {speeds} speeds: a table needs at least 2 points, as many depths as speeds"
            ),
            CurrentTableError::NonFinite {
                index,
                depth,
                speed,
            } => write!(
                f,
                "point {index} (depth {depth} m, speed {speed} m/s) is not finite"
            ),
            CurrentTableError::NotIncreasing {
                index,
                previous,
                depth,
            } => write!(
                f,
                "depth {depth} m at point {index} does not exceed {previous} m before it: depths must increase strictly"
            ),
        }
    }
}

impl std::error::Error for CurrentTableError {}

impl CurrentTable {
    /// A table from depths below the still water line (m, strictly increasing)
    /// and speeds (m/s).
    pub fn new(depths: Vec<f64>, speeds: Vec<f64>) -> Result<CurrentTable, CurrentTableError> {
        if depths.len() < 2 || depths.len() != speeds.len() {
            return Err(CurrentTableError::Points {
                depths: depths.len(),
                speeds: speeds.len(),
            });
        }
        for (index, (&depth, &speed)) in depths.iter().zip(&speeds).enumerate() {
            if !(depth.is_finite() && speed.is_finite()) {
                return Err(CurrentTableError::NonFinite {
                    index,
                    depth,
                    speed,
                });
            }
            if index > 0 && depth <= depths[index - 1] {
                return Err(CurrentTableError::NotIncreasing {
                    index,
                    previous: depths[index - 1],
                    depth,
                });
            }
        }
        let pieces = depths
            .windows(2)
            .zip(speeds.windows(2))
            .map(|(d, v)| {
                let c1 = (v[1] - v[0]) / (d[1] - d[0]);
                (v[0] - c1 * d[0], c1)
            })
            .collect();
        Ok(CurrentTable {
            depths,
            speeds,
            pieces,
        })
    }

    /// The tabulated depths below the still water line (m), strictly increasing.
    pub fn depths(&self) -> &[f64] {
        &self.depths
    }

    /// The tabulated speeds (m/s), one per depth.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// `(c0, c1)` of the linear piece `speed = c0 + c1 d` that holds depth `d`
    /// (constant beyond the ends; at a tabulated depth, the piece below it).
    pub fn piece(&self, d: f64) -> (f64, f64) {
        let last = self.depths.len() - 1;
        if d <= self.depths[0] {
            return (self.speeds[0], 0.0);
        }
        if d >= self.depths[last] {
            return (self.speeds[last], 0.0);
        }
        let j = self.depths.partition_point(|&x| x <= d).clamp(1, last);
        self.pieces[j - 1]
    }

    /// The interpolated speed at depth `d` (m/s).
    pub fn speed(&self, d: f64) -> f64 {
        let (c0, c1) = self.piece(d);
        c0 + c1 * d
    }

    /// The largest |speed| in the table (for scaling).
    pub fn max_speed(&self) -> f64 {
        self.speeds.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Rewrites the linear-profile parameters `vm`, `vd` of a Morison kernel's
    /// parameters `p` (the order of [`Hydro::params`]) to the piece of the table
    /// at the midpoint depth of the element state `x` (node a, node b).
    pub fn linearise(&self, x: &[f64], p: &mut [f64]) {
        let (depth, zs) = (p[10], p[11]);
        let d = zs - 0.5 * (x[2] + x[16]);
        let (c0, c1) = self.piece(d);
        // The kernel's speed is vm + (vd - vm) d / depth.
        p[5] = c0;
        p[6] = c0 + c1 * depth;
    }
}

/// The Morison kernels' last two parameters, which follow from the water
/// depth and the wavenumber: the wave's depth factor
/// `wf = 1 / (1 - exp(-2 k depth))` and `idepth = 1 / depth`. Computed here
/// once per element, not at every evaluation (the factor cost an `exp` and a
/// division per element per evaluation, twice per Newton iteration), with
/// the operations the generated kernels used when they computed them, so
/// the kernels' values are bit for bit those of before.
pub fn hydro_depth_factors(depth: f64, k: f64) -> [f64; 2] {
    [1.0 / (1.0 - (-(depth * (2.0 * k))).exp()), 1.0 / depth]
}

/// Parameters of the hydrodynamic (Morison) effect, SI units. See
/// `docs/discretisation.md` for the meaning and order of the kernel parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Hydro {
    /// Water density (kg/m³).
    pub rho: f64,
    /// Morison drag coefficient `C_D` (dimensionless).
    pub drag_coefficient: f64,
    /// Morison inertia coefficient `C_M` (dimensionless).
    pub inertia_coefficient: f64,
    /// Hydrodynamic diameter (m).
    pub diameter: f64,
    /// Current speed at the still water line and at the mudline (m/s), linear
    /// in between; unused when `current_table` is given.
    pub current_surface: f64,
    /// Current speed at the mudline (m/s); see `current_surface`.
    pub current_mudline: f64,
    /// A tabulated current profile instead of the linear one.
    pub current_table: Option<CurrentTable>,
    /// How current and wave loads combine (default: one drag term on the
    /// summed velocity).
    pub superposition: Superposition,
    /// Unit current direction.
    pub current_direction: [f64; 3],
    /// Water depth (m) and z of the still water line (m).
    pub depth: f64,
    /// z coordinate of the still water line (m); no load acts above it.
    pub still_water_z: f64,
    /// Wave height (m), period (s), wavenumber (1/m), unit horizontal direction,
    /// phase offset (rad, includes `-omega t`). Height 0: no waves.
    pub wave_height: f64,
    /// Wave period (s).
    pub wave_period: f64,
    /// Wavenumber `k` (1/m), from the dispersion relation.
    pub wavenumber: f64,
    /// Unit horizontal wave direction `(bx, by)` in the inertial frame.
    pub wave_direction: [f64; 2],
    /// Phase offset `phi0` of `chi = k (b · x) + phi0` (rad, includes `-omega t`).
    pub phase: f64,
}

impl Hydro {
    /// Whether any current speed in the profile is nonzero.
    pub fn has_current(&self) -> bool {
        match &self.current_table {
            Some(t) => t.max_speed() != 0.0,
            None => self.current_surface != 0.0 || self.current_mudline != 0.0,
        }
    }

    /// The largest current speed anywhere in the profile (m/s, for scaling).
    pub fn max_current(&self) -> f64 {
        match &self.current_table {
            Some(t) => t.max_speed(),
            None => self.current_surface.abs().max(self.current_mudline.abs()),
        }
    }

    /// Whether there are waves (`wave_height` nonzero).
    pub fn has_waves(&self) -> bool {
        self.wave_height != 0.0
    }

    /// The kernel parameters for an element of length `h` (order of
    /// `docs/discretisation.md`).
    pub fn params(&self, h: f64) -> Vec<f64> {
        let omega = std::f64::consts::TAU / self.wave_period;
        let uw = 0.5 * omega * self.wave_height;
        let aw = 0.5 * omega * omega * self.wave_height;
        let [cx, cy, cz] = self.current_direction;
        vec![
            h,
            self.rho,
            self.drag_coefficient,
            self.inertia_coefficient,
            self.diameter,
            self.current_surface,
            self.current_mudline,
            cx,
            cy,
            cz,
            self.depth,
            self.still_water_z,
            uw,
            aw,
            self.wavenumber,
            self.wave_direction[0],
            self.wave_direction[1],
            self.phase,
        ]
        .into_iter()
        .chain(hydro_depth_factors(self.depth, self.wavenumber))
        .collect()
    }
}

/// One effect acting on the rod.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Uniform dead load per length (N/m, inertial): weight or buoyed weight.
    Weight {
        /// Load per length (N/m, inertial components).
        per_length: [f64; 3],
    },
    /// Intrinsic (stress-free) curvature, body components (1/m).
    IntrinsicCurvature {
        /// Intrinsic curvature-twist `w0` (1/m, body components).
        curvature: [f64; 3],
    },
    /// Axial extensibility with axial stiffness `EA` (N).
    Extensible {
        /// Axial stiffness `EA` (N).
        axial_stiffness: f64,
    },
    /// Distributed moment per length (N m/m), inertial or body axes.
    DistributedMoment {
        /// Moment per length (N m/m).
        per_length: [f64; 3],
        /// Axes of `per_length`: inertial (dead) or the body axes of the element
        /// (follower).
        frame: LoadFrame,
    },
    /// A dead point force (N) at interior node `node`.
    PointForce {
        /// Index of the interior node the force acts at.
        node: usize,
        /// The force (N, inertial components).
        force: [f64; 3],
    },
    /// A dead point moment (N m) at interior node `node`.
    PointMoment {
        /// Index of the interior node the moment acts at.
        node: usize,
        /// The moment (N m, inertial components).
        moment: [f64; 3],
    },
    /// Current and waves (Morison).
    Hydro(Hydro),
    /// A dead load per length that varies by element (N/m, inertial, one vector
    /// per element as given to `Rod::new`, joints not counted): the buoyed
    /// weight of a string built from segments.
    WeightProfile {
        /// Load per length of each element (N/m, inertial components).
        per_length: Vec<[f64; 3]>,
    },
    /// Current and waves with a hydrodynamic diameter per element (m, indexed
    /// like `WeightProfile`): a string whose segments differ in outer diameter.
    /// `hydro.diameter` is unused.
    HydroProfile {
        /// The Morison parameters; `hydro.diameter` is unused.
        hydro: Hydro,
        /// Hydrodynamic diameter of each element (m).
        diameters: Vec<f64>,
    },
    /// An intrinsic (stress-free) curvature that varies by element (1/m, body
    /// components, indexed like `WeightProfile`): a rod of segments with
    /// their own stress-free shapes, such as a spool's straight, bend and
    /// straight. The rod needs a joint wherever two neighbouring elements
    /// differ (`Rod::with_joints_before`), so that the internal moment, not
    /// the curvature, is continuous there.
    IntrinsicCurvatureProfile {
        /// Intrinsic curvature-twist `w0` of each element (1/m, body components).
        curvature: Vec<[f64; 3]>,
    },
    /// An effect declared with its kernel in `rodgen/src/model`
    /// ([`crate::kernel::ElementTerm::effect`]), such as `elastic_foundation`:
    /// built, checked and scaled from the declaration alone.
    Declared(Declared),
}

/// The values of a declared effect ([`Effect::Declared`]): its term and one
/// value per component of each of its keys, in the declaration's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Declared {
    term: ElementTerm,
    spec: &'static EffectSpec,
    values: Vec<f64>,
}

/// Why a declared effect could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DeclaredError {
    /// No term declares an effect of this kind.
    UnknownKind(String),
    /// A key given more or fewer components than it has, or a key the
    /// effect does not have.
    Key {
        /// The effect's kind.
        kind: &'static str,
        /// The key as given.
        key: String,
        /// The components it has (0 for a key the effect does not have).
        expected: usize,
        /// The components given.
        found: usize,
    },
    /// A key given twice.
    Repeated {
        /// The effect's kind.
        kind: &'static str,
        /// The key as given.
        key: String,
    },
    /// A key of the effect not given.
    Missing {
        /// The effect's kind.
        kind: &'static str,
        /// The key.
        key: &'static str,
    },
}

impl std::fmt::Display for DeclaredError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeclaredError::UnknownKind(k) => write!(f, "no effect of kind \"{k}\" is declared"),
            DeclaredError::Key {
                kind,
                key,
                expected: 0,
                ..
            } => write!(f, "{kind} has no key \"{key}\""),
            DeclaredError::Key {
                kind,
                key,
                expected,
                found,
            } => write!(f, "{kind}.{key} takes {expected} number(s), {found} given"),
            DeclaredError::Repeated { kind, key } => write!(f, "{kind}.{key} is given twice"),
            DeclaredError::Missing { kind, key } => write!(f, "{kind}.{key} is missing"),
        }
    }
}

impl std::error::Error for DeclaredError {}

impl Declared {
    /// The declared effect of kind `kind` with each key's components:
    /// `values` holds `(key, components)` pairs, every key of the
    /// declaration once. The values' rules are checked with the model
    /// ([`Effect::validate`]).
    pub fn new(kind: &str, values: &[(&str, &[f64])]) -> Result<Declared, DeclaredError> {
        let (term, spec) =
            EffectSpec::find(kind).ok_or_else(|| DeclaredError::UnknownKind(kind.to_string()))?;
        for (key, v) in values {
            if values.iter().filter(|(k, _)| k == key).count() > 1 {
                return Err(DeclaredError::Repeated {
                    kind: spec.kind,
                    key: key.to_string(),
                });
            }
            let expected = spec
                .keys
                .iter()
                .find(|k| k.name == *key)
                .map_or(0, |k| k.len);
            if v.len() != expected {
                return Err(DeclaredError::Key {
                    kind: spec.kind,
                    key: key.to_string(),
                    expected,
                    found: v.len(),
                });
            }
        }
        let mut out = Vec::with_capacity(spec.values());
        for k in spec.keys {
            let (_, v) =
                values
                    .iter()
                    .find(|(name, _)| *name == k.name)
                    .ok_or(DeclaredError::Missing {
                        kind: spec.kind,
                        key: k.name,
                    })?;
            out.extend_from_slice(v);
        }
        Ok(Declared {
            term,
            spec,
            values: out,
        })
    }

    /// The element term the effect runs.
    pub fn term(&self) -> ElementTerm {
        self.term
    }

    /// Its declaration.
    pub fn spec(&self) -> &'static EffectSpec {
        self.spec
    }

    /// The components of key `key`, if the effect has it.
    pub fn value(&self, key: &str) -> Option<&[f64]> {
        let i = self.spec.keys.iter().position(|k| k.name == key)?;
        let o = self.spec.offset(i);
        Some(&self.values[o..o + self.spec.keys[i].len])
    }

    /// Every value, the keys' components in the declaration's order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values, to scale (`Model::with_load_multiplier`).
    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_declared_effect_takes_each_key_once_with_its_components() {
        let normal: &[f64] = &[0.0, 0.0, 1.0];
        let one: &[f64] = &[1.0];
        let ok = Declared::new(
            "elastic_foundation",
            &[("stiffness", one), ("normal", normal), ("offset", one)],
        )
        .unwrap();
        assert_eq!(ok.value("normal"), Some(normal));
        assert_eq!(ok.values(), &[1.0, 0.0, 0.0, 1.0, 1.0]);
        let e = Declared::new(
            "elastic_foundation",
            &[
                ("stiffness", one),
                ("stiffness", one),
                ("normal", normal),
                ("offset", one),
            ],
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "elastic_foundation.stiffness is given twice");
        let e = Declared::new(
            "elastic_foundation",
            &[("stiffness", one), ("normal", one), ("offset", one)],
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "elastic_foundation.normal takes 3 number(s), 1 given"
        );
        let e = Declared::new(
            "elastic_foundation",
            &[("stiffness", one), ("normal", normal)],
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "elastic_foundation.offset is missing");
        assert!(matches!(
            Declared::new("magnetism", &[]),
            Err(DeclaredError::UnknownKind(_))
        ));
    }

    #[test]
    fn a_current_table_interpolates_and_holds_its_end_values() {
        let t = CurrentTable::new(vec![0.0, 10.0, 30.0], vec![1.0, 0.6, 0.2]).unwrap();
        assert_eq!(t.speed(0.0), 1.0);
        assert!((t.speed(5.0) - 0.8).abs() < 1e-15);
        assert!((t.speed(10.0) - 0.6).abs() < 1e-15);
        assert!((t.speed(20.0) - 0.4).abs() < 1e-15);
        assert_eq!(t.speed(-3.0), 1.0);
        assert_eq!(t.speed(100.0), 0.2);
        assert!((t.piece(20.0).1 + 0.02).abs() < 1e-15);
        assert_eq!(t.max_speed(), 1.0);
        // The kernel's linear form vm + (vd - vm) d / depth reproduces the piece.
        let mut p = vec![0.0; 18];
        p[10] = 50.0;
        let mut x = [0.0; 28];
        (x[2], x[16]) = (-18.0, -22.0);
        t.linearise(&x, &mut p);
        assert!((p[5] + (p[6] - p[5]) * 20.0 / 50.0 - 0.4).abs() < 1e-15);
        assert!(matches!(
            CurrentTable::new(vec![0.0, 5.0, 5.0], vec![1.0; 3]),
            Err(CurrentTableError::NotIncreasing { index: 2, .. })
        ));
        assert!(CurrentTable::new(vec![0.0], vec![1.0]).is_err());
        assert!(CurrentTable::new(vec![0.0, f64::NAN], vec![1.0, 1.0]).is_err());
    }
}
