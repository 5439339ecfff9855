//! Distributed and point effects (`MODEL.md` section 6). Each effect maps to its
//! own element kernel; a problem carries only the effects it names, so an absent
//! effect is never evaluated.

use crate::ends::LoadFrame;

/// Parameters of the hydrodynamic (Morison) effect, SI units. See
/// `docs/discretisation.md` for the meaning and order of the kernel parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydro {
    /// Water density (kg/m³).
    pub rho: f64,
    pub drag_coefficient: f64,
    pub inertia_coefficient: f64,
    /// Hydrodynamic diameter (m).
    pub diameter: f64,
    /// Current speed at the still water line and at the mudline (m/s).
    pub current_surface: f64,
    pub current_mudline: f64,
    /// Unit current direction.
    pub current_direction: [f64; 3],
    /// Water depth (m) and z of the still water line (m).
    pub depth: f64,
    pub still_water_z: f64,
    /// Wave height (m), period (s), wavenumber (1/m), unit horizontal direction,
    /// phase offset (rad, includes `-omega t`). Height 0: no waves.
    pub wave_height: f64,
    pub wave_period: f64,
    pub wavenumber: f64,
    pub wave_direction: [f64; 2],
    pub phase: f64,
}

impl Hydro {
    pub fn has_current(&self) -> bool {
        self.current_surface != 0.0 || self.current_mudline != 0.0
    }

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
    }
}

/// One effect acting on the rod.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Uniform dead load per length (N/m, inertial): weight or buoyed weight.
    Weight { per_length: [f64; 3] },
    /// Intrinsic (stress-free) curvature, body components (1/m).
    IntrinsicCurvature { curvature: [f64; 3] },
    /// Axial extensibility with axial stiffness `EA` (N).
    Extensible { axial_stiffness: f64 },
    /// Distributed moment per length (N m/m), inertial or body axes.
    DistributedMoment {
        per_length: [f64; 3],
        frame: LoadFrame,
    },
    /// A dead point force (N) at interior node `node`.
    PointForce { node: usize, force: [f64; 3] },
    /// A dead point moment (N m) at interior node `node`.
    PointMoment { node: usize, moment: [f64; 3] },
    /// Current and waves (Morison).
    Hydro(Hydro),
    /// A dead load per length that varies by element (N/m, inertial, one vector
    /// per element): the buoyed weight of a string built from segments.
    WeightProfile { per_length: Vec<[f64; 3]> },
    /// Current and waves with a hydrodynamic diameter per element (m): a string
    /// whose segments differ in outer diameter. `hydro.diameter` is unused.
    HydroProfile { hydro: Hydro, diameters: Vec<f64> },
}
