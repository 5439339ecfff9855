//! Element effects (`docs/discretisation.md`, "Element effects"): each one an
//! additive contribution to the element residual, emitted as its own kernel, so
//! a scene that does not name an effect never runs its code.

use super::algebra::*;
use super::element::mean_tangent;
use super::{NodeVars, stiff};
use crate::expr::{Ex, c, norm_times};
use crate::kernel::{EffectDecl, Family, Kernel, Key, Rule};
use std::f64::consts::PI;

/// Rows of an element contribution: zero except where set.
struct Rows([Ex; 14]);

impl Rows {
    fn new() -> Self {
        Rows(zero())
    }
    fn set(mut self, start: usize, v: &[Ex]) -> Self {
        self.0[start..start + v.len()].copy_from_slice(v);
        self
    }
    fn done(self) -> Vec<Ex> {
        self.0.to_vec()
    }
}

const POSITION: usize = 0;
const FORCE: usize = 8;
const MOMENT: usize = 11;

fn weight(_x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let h = p[0];
    Rows::new().set(FORCE, &scale(h, v3(&p[1..4]))).done()
}

fn intrinsic_curvature(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let kw0 = stiff(v3(&p[0..3]), v3(&p[3..6]));
    let m = sub(mat_vec(rot(a.q), kw0), mat_vec(rot(b.q), kw0));
    Rows::new().set(MOMENT, &m).done()
}

fn extensible(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let (h, ea) = (p[0], p[1]);
    let t = mean_tangent(&a, &b);
    let axial = dot(mean(a.n, b.n), t);
    let stretch = -(h * (axial / ea));
    Rows::new().set(POSITION, &scale(stretch, t)).done()
}

fn distributed_moment(_x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    Rows::new().set(MOMENT, &scale(p[0], v3(&p[1..4]))).done()
}

fn distributed_moment_body(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let qbar = mean(a.q, b.q);
    let nq = dot(qbar, qbar);
    let mu = mat_vec(rot(qbar), v3(&p[1..4]));
    let hn = p[0] / nq;
    Rows::new().set(MOMENT, &scale(hn, mu)).done()
}

fn point_force(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let force = v3(&p[0..3]);
    let arm = cross(sub(b.r, a.r), force);
    Rows::new()
        .set(FORCE, &force)
        .set(MOMENT, &scale(c(0.5), arm))
        .done()
}

fn point_moment(_x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    Rows::new().set(MOMENT, &v3(&p[0..3])).done()
}

/// A bilateral linear (Winkler) foundation toward the plane `n · r = d`: the
/// force per length `-k (n · rbar - d) n` at the element's midpoint `rbar`.
fn elastic_foundation(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let (h, k, n) = (p[0], p[1], v3(&p[2..5]));
    let gap = dot(n, mean(a.r, b.r)) - p[5];
    Rows::new().set(FORCE, &scale(-(h * (k * gap)), n)).done()
}

/// Which parts of the water velocity field a hydrodynamic kernel carries.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Water {
    /// The current alone: drag, no inertia.
    Current,
    /// The waves alone: drag and inertia.
    Wave,
    /// One drag term on the summed current and wave velocity, and the wave inertia.
    Both,
}

/// The parameters of the three Morison kernels. The last two are derived
/// factors that follow from `depth` and `k` and are computed once per element
/// by `rodcore` (`hydro_depth_factors`), not at every evaluation: the wave's
/// depth factor `wf = 1 / (1 - exp(-2 k depth))` and `idepth = 1 / depth`.
pub const HYDRO_PARAMS: [(&str, &str); 20] = [
    ("h", "m"),
    ("rho", "kg/m^3"),
    ("cd", "1"),
    ("cm", "1"),
    ("D", "m"),
    ("vm", "m/s"),
    ("vd", "m/s"),
    ("cx", "1"),
    ("cy", "1"),
    ("cz", "1"),
    ("depth", "m"),
    ("zs", "m"),
    ("uw", "m/s"),
    ("aw", "m/s^2"),
    ("k", "1/m"),
    ("bx", "1"),
    ("by", "1"),
    ("phi0", "rad"),
    ("wf", "1"),
    ("idepth", "1/m"),
];

/// Morison's equation per length at the point `r` of a rod with unit
/// tangent `t`, normal components, with one drag term on the summed
/// (current + wave) velocity: `(wet, f)`, the load per length being
/// `wet f` (`wet` is 1 at or below the still water line, else 0). `p`
/// holds [`HYDRO_PARAMS`] (its `h` is not read).
pub fn morison(p: &[Ex], r: V3, t: V3, water: Water) -> (Ex, V3) {
    let [
        _h,
        rho,
        cd,
        cm,
        dia,
        vm,
        vd,
        cx,
        cy,
        cz,
        depth,
        zs,
        uw,
        aw,
        k,
        bx,
        by,
        phi0,
        wf,
        idepth,
    ] = std::array::from_fn(|i| p[i]);
    let d = zs - r[2];
    let wet = d.step();
    let current = || {
        let speed = vd + (vm - vd) * ((depth - d) * idepth);
        scale(speed, [cx, cy, cz])
    };
    let wave = || {
        let chi = k * (bx * r[0] + by * r[1]) + phi0;
        let e1 = (-(k * d)).exp();
        let e2 = (-(k * (2.0 * depth - d))).exp();
        // `wf` is `1 / (1 - exp(-2 k depth))`.
        let ch = (e1 + e2) * wf;
        let sh = (e1 - e2) * wf;
        let (cc, sc) = (chi.cos(), chi.sin());
        let u = [uw * (ch * cc * bx), uw * (ch * cc * by), uw * (sh * sc)];
        let acc = [aw * (ch * sc * bx), aw * (ch * sc * by), -(aw * (sh * cc))];
        (u, acc)
    };
    let normal = |v: V3| sub(v, scale(dot(v, t), t));
    let (u, acc) = match water {
        Water::Current => (current(), None),
        Water::Wave => {
            let (u, acc) = wave();
            (u, Some(acc))
        }
        Water::Both => {
            let (u, acc) = wave();
            (add(current(), u), Some(acc))
        }
    };
    let drag_coef = 0.5 * rho * cd * dia;
    let mut f = scale(drag_coef, norm_times(normal(u)));
    if let Some(acc) = acc {
        let inertia_coef = rho * cm * (PI / 4.0 * (dia * dia));
        f = add(f, scale(inertia_coef, normal(acc)));
    }
    (wet, f)
}

/// Morison's equation on the element midpoint, normal components, with one drag
/// term on the summed (current + wave) velocity.
fn hydro(x: &[Ex], p: &[Ex], water: Water) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let t = mean_tangent(&a, &b);
    let rbar = mean(a.r, b.r);
    let (wet, f) = morison(p, rbar, t, water);
    let hw = p[0] * wet;
    Rows::new().set(FORCE, &scale(hw, f)).done()
}

/// The weight and the Morison loads, the effects of the landing string and
/// of most scenes, get lane copies.
pub fn kernels() -> Vec<Kernel> {
    use Family::Element as E;
    vec![
        Kernel::new(
            "weight",
            E,
            "Uniform dead load per length (weight, buoyed weight).",
            &[("h", "m"), ("wx", "N/m"), ("wy", "N/m"), ("wz", "N/m")],
            weight,
        )
        .applies_loads()
        .with_lanes(),
        Kernel::new(
            "intrinsic_curvature",
            E,
            "Intrinsic (stress-free) curvature w0: m = A(q) K (w - w0).",
            &[
                ("A", "N m^2"),
                ("B", "N m^2"),
                ("C", "N m^2"),
                ("w01", "1/m"),
                ("w02", "1/m"),
                ("w03", "1/m"),
            ],
            intrinsic_curvature,
        ),
        Kernel::new(
            "extensible",
            E,
            "Axial extensibility: r' = (1 + N / EA) d3.",
            &[("h", "m"), ("EA", "N")],
            extensible,
        ),
        Kernel::new(
            "distributed_moment",
            E,
            "Distributed moment per length, inertial axes.",
            &[("h", "m"), ("mux", "N m/m"), ("muy", "N m/m"), ("muz", "N m/m")],
            distributed_moment,
        )
        .applies_loads(),
        Kernel::new(
            "distributed_moment_body",
            E,
            "Distributed moment per length, body axes (follower).",
            &[("h", "m"), ("mu1", "N m/m"), ("mu2", "N m/m"), ("mu3", "N m/m")],
            distributed_moment_body,
        )
        .applies_loads(),
        Kernel::new(
            "point_force",
            E,
            "Dead point force applied at the element's node b.",
            &[("Px", "N"), ("Py", "N"), ("Pz", "N")],
            point_force,
        )
        .applies_loads(),
        Kernel::new(
            "point_moment",
            E,
            "Dead point moment applied at the element's node b.",
            &[("Mx", "N m"), ("My", "N m"), ("Mz", "N m")],
            point_moment,
        )
        .applies_loads(),
        Kernel::new(
            "hydro_current",
            E,
            "Morison drag on a current (normal velocity components).",
            &HYDRO_PARAMS,
            |x, p| hydro(x, p, Water::Current),
        )
        .applies_loads()
        .with_lanes(),
        Kernel::new(
            "hydro_wave",
            E,
            "Morison drag and inertia in Airy waves (normal components).",
            &HYDRO_PARAMS,
            |x, p| hydro(x, p, Water::Wave),
        )
        .applies_loads()
        .with_lanes(),
        Kernel::new(
            "hydro",
            E,
            "Morison drag on the summed current and wave velocity, plus wave inertia (normal components).",
            &HYDRO_PARAMS,
            |x, p| hydro(x, p, Water::Both),
        )
        .applies_loads()
        .with_lanes(),
        Kernel::new(
            "elastic_foundation",
            E,
            "Linear elastic (Winkler) foundation, bilateral, toward the plane n · r = d: force per length -k (n · r - d) n.",
            &[("h", "m"), ("k", "N/m^2"), ("nx", "1"), ("ny", "1"), ("nz", "1"), ("d", "m")],
            elastic_foundation,
        )
        .applies_loads()
        .as_effect(EffectDecl {
            kind: "elastic_foundation",
            length: Some("h"),
            keys: vec![
                Key::number("stiffness", "N/m^2", "k", Rule::NonNegative).sample(10.0, 1e3),
                Key::vector("normal", "1", ["nx", "ny", "nz"], Rule::UnitVector),
                Key::number("offset", "m", "d", Rule::Finite),
            ],
            keeps_roll_gauge: true,
            restrains_spin: true,
        }),
    ]
}
