//! A seabed given as a rectangular grid of heights `z(x, y)` (m, inertial Z
//! up), bilinear on each cell (`docs/contact.md`, "Bathymetry").
//!
//! On the cell `[x_i, x_{i+1}] × [y_j, y_{j+1}]` the height is
//! `h = a0 + a1 u + a2 v + a3 u v` with `u = x - x_i`, `v = y - y_j`, so its
//! slopes `h_x = a1 + a3 v`, `h_y = a2 + a3 u` and its twist `h_xy = a3`
//! are exact, and `h_xx = h_yy = 0`. A bilinear interpolant reproduces a
//! plane exactly (`a3 = 0` to rounding). The upward unit normal is
//! `n = (-h_x, -h_y, 1) / m`, `m = sqrt(1 + h_x² + h_y²)`, and the gap of a
//! point `r` is `g = (z - h(x, y)) / m` (m): the vertical gap times `n_z`,
//! which is the distance along the normal on a plane and its first-order
//! value on a curved cell, zero exactly where the vertical gap is.
//!
//! Beyond the grid the height is the edge value held: `x` and `y` are
//! clamped to the grid's extent before the cell is evaluated, so the surface
//! outside is the edge's profile extruded outward (its slope across the
//! edge zero). It is defined and continuous so that Newton iterates may
//! cross it; a solved state resting on it is refused by the scene
//! (`spanrod solve`), and [`Bathymetry::contains`] tells a caller of the
//! library.

use crate::contact::{
    SeabedError, SeabedFriction, Slide, Slip, check_complementarity, check_smoothing,
    check_stiffness,
};
use std::sync::Arc;

/// A grid of seabed heights, bilinear between its nodes, rigid (the
/// default) or of linear soil ([`Bathymetry::with_stiffness`]); the
/// companion of the plane [`crate::contact::Seabed`], with the same
/// contact rows (`docs/contact.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct Bathymetry {
    grid: Arc<Grid>,
    complementarity: f64,
    smoothing: f64,
    stiffness: Option<f64>,
    /// Coulomb friction along a stated slip
    /// ([`Bathymetry::with_anisotropic_friction`]); `None` frictionless.
    friction: Option<SeabedFriction>,
    /// The vertical shift of every height at load factor 0 on a load path
    /// (m, not positive): set from the start state by
    /// `System::anchor_start` so that the start is above the surface, which
    /// then rises with the load factor to the given heights (as the plane's
    /// offset does). `None`: the given heights at every load factor.
    pub(crate) start: Option<f64>,
}

#[derive(Debug, PartialEq)]
struct Grid {
    x: Vec<f64>,
    y: Vec<f64>,
    /// `z[j * x.len() + i]`, the height at `(x[i], y[j])`.
    z: Vec<f64>,
}

/// The surface at a point's `(x, y)` and the point's gap, with their
/// derivatives with respect to the point's position (exact on the cell the
/// point's clamped `(x, y)` is evaluated on).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// The height `h(x, y)` (m).
    pub height: f64,
    /// The slopes `(h_x, h_y)` (zero across an edge beyond the grid).
    pub slope: [f64; 2],
    /// The twist `h_xy`, `∂h_x/∂y = ∂h_y/∂x` (1/m; zero beyond the grid).
    pub twist: f64,
    /// The gap `g = (z - h) / m` (m).
    pub gap: f64,
    /// `∂g / ∂r` (1).
    pub dgap: [f64; 3],
    /// The unit upward normal `n`.
    pub normal: [f64; 3],
    /// `dnormal[q] = ∂n / ∂r_q` (1/m); zero for `q = z`.
    pub dnormal: [[f64; 3]; 3],
}

impl Bathymetry {
    /// The grid of heights `z[j][i]` at `(x[i], y[j])` (m, inertial Z up):
    /// one row of `z` per `y`, each row as long as `x`. Each axis needs at
    /// least 2 finite, strictly increasing coordinates, and every height
    /// must be finite. A bad value is a [`SeabedError`] naming the field
    /// (`x`, `y`, `z` (the number of rows) or `z row` (the row)), its value
    /// and the rule.
    pub fn new(x: Vec<f64>, y: Vec<f64>, z: Vec<Vec<f64>>) -> Result<Bathymetry, SeabedError> {
        for (field, axis) in [("x", &x), ("y", &y)] {
            if axis.len() < 2 {
                return Err(SeabedError {
                    field,
                    value: axis.clone(),
                    rule: "needs at least 2 coordinates (m)",
                });
            }
            if !axis.iter().all(|v| v.is_finite()) {
                return Err(SeabedError {
                    field,
                    value: axis.clone(),
                    rule: "every coordinate must be finite (m)",
                });
            }
            if axis.windows(2).any(|w| w[1] <= w[0]) {
                return Err(SeabedError {
                    field,
                    value: axis.clone(),
                    rule: "coordinates must be strictly increasing (m)",
                });
            }
        }
        if z.len() != y.len() {
            return Err(SeabedError {
                field: "z",
                value: vec![z.len() as f64],
                rule: "needs one row per y coordinate (the value is the number of rows)",
            });
        }
        let mut flat = Vec::with_capacity(x.len() * y.len());
        for row in &z {
            if row.len() != x.len() {
                return Err(SeabedError {
                    field: "z row",
                    value: row.clone(),
                    rule: "every row of z needs one height per x coordinate",
                });
            }
            if !row.iter().all(|v| v.is_finite()) {
                return Err(SeabedError {
                    field: "z row",
                    value: row.clone(),
                    rule: "every height must be finite (m)",
                });
            }
            flat.extend_from_slice(row);
        }
        Ok(Bathymetry {
            grid: Arc::new(Grid { x, y, z: flat }),
            complementarity: crate::contact::COMPLEMENTARITY_FACTOR,
            smoothing: crate::contact::SMOOTHING_FACTOR,
            stiffness: None,
            friction: None,
            start: None,
        })
    }

    /// The same grid made of linear soil of normal stiffness `k` (N/m²), as
    /// [`crate::contact::Seabed::with_stiffness`], the penetration being
    /// `max(0, -g)` with the grid's gap `g`. `k` must be positive and finite.
    pub fn with_stiffness(mut self, k: f64) -> Result<Bathymetry, SeabedError> {
        self.stiffness = Some(check_stiffness(k)?);
        Ok(self)
    }

    /// The same grid with axial Coulomb friction of coefficient `axial`,
    /// fully mobilised along `slide`, as
    /// [`crate::contact::Seabed::with_friction`], each node's frame on the
    /// grid's tangent plane there (`docs/contact.md`, "Friction on a
    /// grid"), rigid or of soil.
    pub fn with_friction(self, axial: f64, slide: Slide) -> Result<Bathymetry, SeabedError> {
        self.with_anisotropic_friction(axial, 0.0, slide.into())
    }

    /// The same grid with Coulomb friction of axial coefficient `axial` and
    /// lateral coefficient `lateral`, fully mobilised along `slip`, as
    /// [`crate::contact::Seabed::with_anisotropic_friction`] (the same
    /// rules, [`SeabedFriction::new`]): at a node pressed with a contact
    /// force `P` the friction `P (k_a t + k_l m)`, `t` the direction of the
    /// guarded element's chord on the grid's tangent plane at the node and
    /// `m = n × t`, `n` the grid's normal there. On soil
    /// ([`Bathymetry::with_stiffness`], before or after) `P` is the soil's
    /// force at the node and `t`, `m` the frame of the element that carries
    /// the node's friction, on the tangent plane at the node
    /// (`docs/contact.md`, "Friction on soil").
    pub fn with_anisotropic_friction(
        mut self,
        axial: f64,
        lateral: f64,
        slip: Slip,
    ) -> Result<Bathymetry, SeabedError> {
        self.friction = Some(SeabedFriction::new(axial, lateral, slip)?);
        Ok(self)
    }

    /// The grid's friction, `None` where it is frictionless.
    pub fn friction(&self) -> Option<SeabedFriction> {
        self.friction
    }

    /// The same grid with the complementarity factor `factor`, as
    /// [`crate::contact::Seabed::with_complementarity_factor`].
    pub fn with_complementarity_factor(mut self, factor: f64) -> Result<Bathymetry, SeabedError> {
        self.complementarity = check_complementarity(factor)?;
        Ok(self)
    }

    /// The same grid with the smoothing factor `factor`, as
    /// [`crate::contact::Seabed::with_smoothing_factor`].
    pub fn with_smoothing_factor(mut self, factor: f64) -> Result<Bathymetry, SeabedError> {
        self.smoothing = check_smoothing(factor)?;
        Ok(self)
    }

    /// The soil's normal stiffness (N/m²); `None` for the rigid grid.
    pub fn stiffness(&self) -> Option<f64> {
        self.stiffness
    }

    /// The smoothing factor ([`Bathymetry::with_smoothing_factor`]).
    pub fn smoothing_factor(&self) -> f64 {
        self.smoothing
    }

    /// The complementarity factor
    /// ([`Bathymetry::with_complementarity_factor`]).
    pub fn complementarity_factor(&self) -> f64 {
        self.complementarity
    }

    /// The grid's x coordinates (m).
    pub fn x(&self) -> &[f64] {
        &self.grid.x
    }

    /// The grid's y coordinates (m).
    pub fn y(&self) -> &[f64] {
        &self.grid.y
    }

    /// The height given at grid node `(x[i], y[j])` (m).
    pub fn node_height(&self, i: usize, j: usize) -> Option<f64> {
        (i < self.grid.x.len())
            .then(|| self.grid.z.get(j * self.grid.x.len() + i).copied())
            .flatten()
    }

    /// Whether `(x, y)` lies on the grid (its edges included); outside it
    /// the height is the edge value held.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let g = &*self.grid;
        let inside = |v: f64, a: &[f64]| a[0] <= v && v <= a[a.len() - 1];
        inside(x, &g.x) && inside(y, &g.y)
    }

    /// The height of the surface at `(x, y)` (m), the edge value held
    /// beyond the grid.
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        self.local([x, y, 0.0], 0.0).height
    }

    /// The unit upward normal of the surface at `(x, y)`.
    pub fn normal_at(&self, x: f64, y: f64) -> [f64; 3] {
        self.local([x, y, 0.0], 0.0).normal
    }

    /// The gap of `r` (m, positive above the surface).
    pub fn gap(&self, r: [f64; 3]) -> f64 {
        self.local(r, 0.0).gap
    }

    /// The vertical shift of the heights along a load path at load factor
    /// `lambda` (m): from the start's at 0 to zero at 1, linearly; zero
    /// without a start shift and at `lambda >= 1` exactly.
    pub fn shift_at(&self, lambda: f64) -> f64 {
        match self.start {
            Some(s0) if lambda < 1.0 => (1.0 - lambda) * s0,
            _ => 0.0,
        }
    }

    /// The surface below `r` and the gap of `r`, with every height shifted
    /// by `shift` (m), and their derivatives with respect to `r`.
    pub fn local(&self, r: [f64; 3], shift: f64) -> Local {
        let g = &*self.grid;
        let nx = g.x.len();
        // The cell and the point's offsets in it; a coordinate beyond the
        // grid is clamped (the edge value held), which makes the slope
        // across that edge zero.
        let cell = |v: f64, a: &[f64]| -> (usize, f64, f64, bool) {
            let last = a.len() - 1;
            let inside = a[0] <= v && v <= a[last];
            let c = v.clamp(a[0], a[last]);
            // The last index `k` with `a[k] <= c`, at most `last - 1`.
            let k = a
                .partition_point(|&t| t <= c)
                .saturating_sub(1)
                .min(last - 1);
            (k, c - a[k], a[k + 1] - a[k], inside)
        };
        let (i, u, dx, in_x) = cell(r[0], &g.x);
        let (j, v, dy, in_y) = cell(r[1], &g.y);
        let z00 = g.z[j * nx + i];
        let z10 = g.z[j * nx + i + 1];
        let z01 = g.z[(j + 1) * nx + i];
        let z11 = g.z[(j + 1) * nx + i + 1];
        let a1 = (z10 - z00) / dx;
        let a2 = (z01 - z00) / dy;
        let a3 = (z11 - z10 - z01 + z00) / (dx * dy);
        let height = z00 + a1 * u + a2 * v + a3 * u * v + shift;
        let hx = if in_x { a1 + a3 * v } else { 0.0 };
        let hy = if in_y { a2 + a3 * u } else { 0.0 };
        let hxy = if in_x && in_y { a3 } else { 0.0 };
        let m = (1.0 + hx * hx + hy * hy).sqrt();
        // ∂m/∂x = h_y h_xy / m, ∂m/∂y = h_x h_xy / m (h_xx = h_yy = 0).
        let dm = [hy * hxy / m, hx * hxy / m];
        let big_n = [-hx, -hy, 1.0];
        // ∂N/∂x = (0, -h_xy, 0), ∂N/∂y = (-h_xy, 0, 0).
        let dbig_n = [[0.0, -hxy, 0.0], [-hxy, 0.0, 0.0]];
        let normal = big_n.map(|c| c / m);
        let mut dnormal = [[0.0; 3]; 3];
        for q in 0..2 {
            for k in 0..3 {
                dnormal[q][k] = dbig_n[q][k] / m - big_n[k] * dm[q] / (m * m);
            }
        }
        let vertical = r[2] - height;
        let gap = vertical / m;
        let dgap = [
            -hx / m - vertical * dm[0] / (m * m),
            -hy / m - vertical * dm[1] / (m * m),
            1.0 / m,
        ];
        Local {
            height,
            slope: [hx, hy],
            twist: hxy,
            gap,
            dgap,
            normal,
            dnormal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn valley() -> Bathymetry {
        Bathymetry::new(
            vec![-2.0, 0.0, 1.5, 4.0],
            vec![-1.0, 0.5, 3.0],
            vec![
                vec![1.0, -0.5, 0.2, 0.7],
                vec![0.8, -1.0, 0.1, 0.9],
                vec![1.3, -0.2, 0.6, 0.3],
            ],
        )
        .expect("a valid grid")
    }

    /// The heights at the nodes are the given ones, a plane is reproduced
    /// exactly, and inside a cell the gap's and the normal's derivatives are
    /// their central differences (the cell is bilinear, so they are exact
    /// there); beyond the grid the edge value is held.
    #[test]
    fn the_grid_interpolates_bilinearly_with_exact_derivatives() {
        let b = valley();
        for (j, &y) in b.y().iter().enumerate() {
            for (i, &x) in b.x().iter().enumerate() {
                let given = b.node_height(i, j).unwrap();
                assert!((b.height_at(x, y) - given).abs() < 1e-15, "node {i} {j}");
            }
        }
        let plane = |x: f64, y: f64| -3.0 + 0.2 * x - 0.35 * y;
        let (xs, ys) = (vec![-5.0, 1.0, 2.0, 9.0], vec![-4.0, 0.0, 7.0]);
        let z = ys
            .iter()
            .map(|&y| xs.iter().map(|&x| plane(x, y)).collect())
            .collect();
        let p = Bathymetry::new(xs, ys, z).unwrap();
        for (x, y) in [(0.3, -1.2), (4.0, 5.5), (-4.9, 6.9)] {
            assert!((p.height_at(x, y) - plane(x, y)).abs() < 1e-14);
            let n = p.normal_at(x, y);
            let m = (1.0f64 + 0.04 + 0.35 * 0.35).sqrt();
            assert!((n[0] + 0.2 / m).abs() < 1e-15 && (n[1] - 0.35 / m).abs() < 1e-15);
        }
        let h = 1e-6;
        for r in [[0.7, 1.1, 0.4], [-1.2, -0.3, -2.0], [3.1, 2.2, 0.9]] {
            let l = b.local(r, -0.25);
            for q in 0..3 {
                let (mut rp, mut rm) = (r, r);
                rp[q] += h;
                rm[q] -= h;
                let (lp, lm) = (b.local(rp, -0.25), b.local(rm, -0.25));
                let fd = (lp.gap - lm.gap) / (2.0 * h);
                assert!((fd - l.dgap[q]).abs() < 1e-8, "gap {q}: {fd} {}", l.dgap[q]);
                for k in 0..3 {
                    let fd = (lp.normal[k] - lm.normal[k]) / (2.0 * h);
                    assert!((fd - l.dnormal[q][k]).abs() < 1e-8, "normal {q} {k}");
                }
            }
        }
        // Beyond the grid: the edge's value, flat across the edge.
        assert_eq!(b.height_at(-7.0, 0.5), b.height_at(-2.0, 0.5));
        assert!((b.height_at(9.0, 9.0) - b.node_height(3, 2).unwrap()).abs() < 1e-15);
        assert_eq!(b.local([9.0, 1.0, 0.0], 0.0).slope[0], 0.0);
        assert!(!b.contains(9.0, 1.0) && b.contains(4.0, 3.0));
    }

    #[test]
    fn bad_grids_are_refused_naming_the_field() {
        let e = Bathymetry::new(vec![0.0], vec![0.0, 1.0], vec![vec![0.0], vec![0.0]]);
        assert_eq!(e.unwrap_err().field, "x");
        let e = Bathymetry::new(vec![0.0, 1.0], vec![1.0, 1.0], vec![vec![0.0; 2]; 2]);
        assert!(e.unwrap_err().rule.contains("strictly increasing"));
        let e = Bathymetry::new(vec![0.0, f64::NAN], vec![0.0, 1.0], vec![vec![0.0; 2]; 2]);
        assert!(e.unwrap_err().rule.contains("finite"));
        let e = Bathymetry::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 3]);
        assert_eq!(e.unwrap_err().field, "z");
        let e = Bathymetry::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![0.0; 2], vec![0.0]],
        );
        assert_eq!(e.unwrap_err().field, "z row");
        let e = Bathymetry::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 2]).unwrap();
        assert!(e.clone().with_stiffness(-1.0).is_err());
        assert!(e.with_stiffness(1e5).unwrap().stiffness().is_some());
    }

    /// Friction on a grid is taken with the plane's rules
    /// (`SeabedFriction::new`), rigid or of soil in either order.
    #[test]
    fn friction_takes_the_planes_rules() {
        let g = valley().with_friction(0.3, Slide::TowardP0).unwrap();
        assert_eq!(g.friction().map(|f| f.axial), Some(0.3));
        let e = valley()
            .with_anisotropic_friction(0.0, 0.3, Slip::TOWARD_PL)
            .unwrap_err();
        assert_eq!((e.field, e.value), ("lateral friction", vec![0.3]));
        let e = valley()
            .with_anisotropic_friction(-0.1, 0.0, Slip::TOWARD_PL)
            .unwrap_err();
        assert_eq!(e.field, "axial friction");
        let soil = valley().with_stiffness(1e4).unwrap();
        for g in [
            g.clone().with_stiffness(1e4).unwrap(),
            soil.with_friction(0.3, Slide::TowardP0).unwrap(),
        ] {
            assert_eq!(
                (g.stiffness(), g.friction().map(|f| f.axial)),
                (Some(1e4), Some(0.3))
            );
        }
    }
}
