//! A directional survey: stations of measured depth, inclination and
//! azimuth, and the well path between them by minimum curvature.

use super::error::{StationField, SurveyError};
use std::f64::consts::PI;

/// A vector in the survey frame: north, east and down (m for a position, the
/// down component of a position being its true vertical depth, TVD).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nev {
    /// Component along north.
    pub north: f64,
    /// Component along east.
    pub east: f64,
    /// Component along the downward vertical (TVD for a position).
    pub down: f64,
}

impl Nev {
    /// `(north, east, down)`.
    pub const fn new(north: f64, east: f64, down: f64) -> Nev {
        Nev { north, east, down }
    }

    /// The same vector on spanrod's inertial axes (Z up): `x` = east,
    /// `y` = north, `z` = −down (the east-north-up frame, right-handed as
    /// north-east-down is).
    pub fn inertial(self) -> [f64; 3] {
        [self.east, self.north, -self.down]
    }

    fn array(self) -> [f64; 3] {
        [self.north, self.east, self.down]
    }

    fn from_array(a: [f64; 3]) -> Nev {
        Nev::new(a[0], a[1], a[2])
    }
}

/// A survey station as stored: measured depth (m) and the direction of the
/// hole there, inclination from the downward vertical and azimuth clockwise
/// from north seen from above, both in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// Measured depth along the hole (m).
    pub measured_depth: f64,
    /// Inclination from the downward vertical (rad, in `[0, π]`).
    pub inclination: f64,
    /// Azimuth from north towards east (rad).
    pub azimuth: f64,
}

impl Station {
    /// The unit tangent (north, east, down) of inclination `I` and azimuth
    /// `A`: `(sin I cos A, sin I sin A, cos I)`.
    fn tangent(&self) -> [f64; 3] {
        let (si, ci) = self.inclination.sin_cos();
        let (sa, ca) = self.azimuth.sin_cos();
        [si * ca, si * sa, ci]
    }
}

/// The well path at one measured depth ([`Survey::at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurveyPoint {
    /// Measured depth (m).
    pub measured_depth: f64,
    /// Position (m): north, east and TVD from the survey's reference point.
    pub position: Nev,
    /// Unit tangent pointing down the hole (towards larger measured depth).
    pub tangent: Nev,
    /// Inclination of the tangent (rad, in `[0, π]`).
    pub inclination: f64,
    /// Azimuth of the tangent (rad, in `[0, 2π)`; 0 where the hole is
    /// vertical and the azimuth is undefined).
    pub azimuth: f64,
    /// Curvature of the path (rad/m): the dogleg severity of the section,
    /// constant along it under minimum curvature.
    pub curvature: f64,
    /// Index of the section (`i` for stations `i`, `i + 1`) the point is in;
    /// a station belongs to the section below it, the last to the last.
    pub section: usize,
    /// Hole diameter (m) of the section, `None` for a survey given none.
    pub hole_diameter: Option<f64>,
}

impl SurveyPoint {
    /// The dogleg severity in the drilling unit, degrees per 30 m.
    pub fn dogleg_severity_deg_per_30m(&self) -> f64 {
        self.curvature.to_degrees() * 30.0
    }
}

/// The circular arc of one section: the data minimum curvature derives from
/// its two stations.
#[derive(Clone, Copy, Debug)]
struct Arc {
    /// Unit tangent at the upper station (north, east, down).
    t0: [f64; 3],
    /// Unit vector normal to `t0` in the plane of the arc, towards the lower
    /// station's tangent; zero on a straight section.
    n: [f64; 3],
    /// Dogleg angle (rad).
    dogleg: f64,
    /// Section length (m).
    length: f64,
}

impl Arc {
    fn new(a: &Station, b: &Station, section: usize) -> Result<Arc, SurveyError> {
        let t0 = a.tangent();
        let t1 = b.tangent();
        let cos = dot(t0, t1);
        // The part of t1 normal to t0: |perp| = sin(dogleg). atan2 of the
        // sine and the cosine keeps every digit of a small dogleg, where
        // acos of the cosine would lose half of them.
        let perp = sub(t1, scale(t0, cos));
        let sin = norm(perp);
        // The dogleg from the angles by the haversine form of the spherical
        // law of cosines, `sin²(β/2) = sin²(ΔI/2) + sin I0 sin I1
        // sin²(ΔA/2)`: exact to rounding in the angle differences however
        // small, where the tangents' difference or acos of their dot product
        // would lose the digits the tangents share. Past a right angle the
        // vectors' atan2 is as good and keeps β near π accurate.
        let half_inc = (0.5 * (b.inclination - a.inclination)).sin();
        let half_azi = (0.5 * (b.azimuth - a.azimuth)).sin();
        let hav =
            half_inc * half_inc + a.inclination.sin() * b.inclination.sin() * half_azi * half_azi;
        let dogleg = if hav < 0.5 {
            2.0 * hav.sqrt().asin()
        } else {
            sin.atan2(cos)
        };
        // Within 1e-9 rad of opposite, the arc's plane would be set by the
        // rounding of the tangents.
        if PI - dogleg < 1e-9 {
            return Err(SurveyError::ReversedSection { section });
        }
        let n = if sin > 0.0 {
            scale(perp, 1.0 / sin)
        } else {
            [0.0; 3]
        };
        Ok(Arc {
            t0,
            n,
            dogleg,
            length: b.measured_depth - a.measured_depth,
        })
    }

    /// The displacement from the upper station and the unit tangent at
    /// distance `u` (m) along the arc. With `φ = β u / L` the arc's turned
    /// angle and `R = L / β` its radius, the path is
    /// `R [sin φ t0 + (1 − cos φ) n]`, written as `u sinc φ t0 + u
    /// versinc φ n` so a small or zero dogleg loses no digits.
    fn at(&self, u: f64) -> ([f64; 3], [f64; 3]) {
        let phi = self.dogleg * (u / self.length);
        let (s, c) = phi.sin_cos();
        let along = u * sinc(phi);
        let across = u * versinc(phi);
        let r = add(scale(self.t0, along), scale(self.n, across));
        let t = add(scale(self.t0, c), scale(self.n, s));
        (r, t)
    }

    fn curvature(&self) -> f64 {
        self.dogleg / self.length
    }
}

/// `sin x / x`, 1 at 0.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// `(1 − cos x) / x = 2 sin²(x/2) / x`, 0 at 0.
fn versinc(x: f64) -> f64 {
    let h = 0.5 * x;
    h * sinc(h).powi(2)
}

/// The ratio factor of minimum curvature, `RF = (2 / β) tan(β / 2)`: the
/// station-to-station displacement is `(L / 2) RF (t0 + t1)`. Below
/// `β = 1e-4` its Taylor series `1 + β²/12 + β⁴/120` (the next term is
/// `17 β⁶ / 20160`, below 1e-27) replaces the quotient, whose limit at
/// `β = 0` is 1.
pub fn ratio_factor(dogleg: f64) -> f64 {
    if dogleg.abs() < 1e-4 {
        let b2 = dogleg * dogleg;
        1.0 + b2 / 12.0 * (1.0 + b2 / 10.0)
    } else {
        let h = 0.5 * dogleg;
        h.tan() / h
    }
}

/// A directional survey, validated, with the positions of its stations by
/// minimum curvature.
///
/// Stations are given as drilling engineers write them: measured depth (m),
/// inclination and azimuth in degrees. They are stored and computed with in
/// radians ([`Station`]). The first station sits at the tie-in position
/// (north, east, TVD; the origin unless [`Survey::with_tie_in`] gives one).
/// Between two stations the hole is the circular arc tangent to both
/// directions (minimum curvature), so position, tangent and curvature are
/// defined at every measured depth in the survey's range ([`Survey::at`]).
#[derive(Clone, Debug)]
pub struct Survey {
    stations: Vec<Station>,
    /// Station positions (north, east, down), derived from `stations` and
    /// the tie-in by [`Survey::build`] only.
    positions: Vec<[f64; 3]>,
    arcs: Vec<Arc>,
    /// Hole diameter (m) per section, if given.
    hole: Option<Vec<f64>>,
}

impl Survey {
    /// The survey of `stations`, each `[measured depth (m), inclination
    /// (degrees), azimuth (degrees)]`, tied in at the origin.
    ///
    /// The rules, each refusal naming the station's index (from 0), the
    /// field, the value and the rule: at least 2 stations; measured depth
    /// finite and strictly increasing; inclination in `[0, 180]`; azimuth
    /// finite (taken modulo 360); no section whose two directions are
    /// opposite (the arc between them is not unique).
    pub fn from_degrees(stations: &[[f64; 3]]) -> Result<Survey, SurveyError> {
        Self::from_degrees_with_tie_in(stations, Nev::new(0.0, 0.0, 0.0))
    }

    /// As [`Survey::from_degrees`], the first station at `tie_in` (m, north,
    /// east, TVD), each component finite.
    pub fn from_degrees_with_tie_in(
        stations: &[[f64; 3]],
        tie_in: Nev,
    ) -> Result<Survey, SurveyError> {
        if stations.len() < 2 {
            return Err(SurveyError::TooFewStations {
                given: stations.len(),
            });
        }
        check_tie_in(tie_in)?;
        let mut out = Vec::with_capacity(stations.len());
        for (index, &[md, inc, azi]) in stations.iter().enumerate() {
            let bad = |field, rule| SurveyError::Station {
                index,
                field,
                value: match field {
                    StationField::MeasuredDepth => md,
                    StationField::Inclination => inc,
                    StationField::Azimuth => azi,
                },
                rule,
            };
            if !md.is_finite() {
                return Err(bad(StationField::MeasuredDepth, "must be finite"));
            }
            if let Some(prev) = out.last().map(|s: &Station| s.measured_depth)
                && md <= prev
            {
                return Err(SurveyError::Station {
                    index,
                    field: StationField::MeasuredDepth,
                    value: md,
                    rule: "must be greater than the previous station's",
                });
            }
            if !(0.0..=180.0).contains(&inc) {
                return Err(bad(StationField::Inclination, "must be in [0, 180]"));
            }
            if !azi.is_finite() {
                return Err(bad(StationField::Azimuth, "must be finite"));
            }
            out.push(Station {
                measured_depth: md,
                inclination: inc.to_radians(),
                azimuth: azi.rem_euclid(360.0).to_radians(),
            });
        }
        Self::build(out, tie_in.array(), None)
    }

    /// The hole of diameter `hole_diameter` (m) along this survey's well
    /// path, for a pipe of outer diameter `pipe_diameter` (m): the contact
    /// surface of a stiff string inside it ([`rodcore::contact::Wellbore`],
    /// `docs/contact.md`, "Wellbore"), on spanrod's inertial axes
    /// ([`Nev::inertial`]), its top at the first station's position. One
    /// diameter for the whole path (the per-section diameters of
    /// [`Survey::with_hole_diameters`] are the soft string's); the hole must
    /// be wider than the pipe.
    pub fn hole(
        &self,
        hole_diameter: f64,
        pipe_diameter: f64,
    ) -> Result<rodcore::contact::Wellbore, rodcore::contact::WellboreError> {
        let inertial = |v: [f64; 3]| Nev::from_array(v).inertial();
        let arcs: Vec<rodcore::contact::PathArc> = self
            .arcs
            .iter()
            .map(|a| rodcore::contact::PathArc {
                tangent: inertial(a.t0),
                normal: inertial(a.n),
                dogleg: a.dogleg,
                length: a.length,
            })
            .collect();
        rodcore::contact::Wellbore::new(
            inertial(self.positions[0]),
            &arcs,
            hole_diameter,
            pipe_diameter,
        )
    }

    /// The same survey with its first station at `tie_in` (m, north, east,
    /// TVD), each component finite.
    pub fn with_tie_in(self, tie_in: Nev) -> Result<Survey, SurveyError> {
        check_tie_in(tie_in)?;
        Self::build(self.stations, tie_in.array(), self.hole)
    }

    /// The same survey with the hole diameter (m) of each section, one per
    /// pair of consecutive stations, each finite and positive.
    pub fn with_hole_diameters(mut self, diameters: &[f64]) -> Result<Survey, SurveyError> {
        if diameters.len() != self.arcs.len() {
            return Err(SurveyError::HoleDiameterCount {
                sections: self.arcs.len(),
                given: diameters.len(),
            });
        }
        if let Some((section, &value)) = diameters
            .iter()
            .enumerate()
            .find(|(_, d)| !(d.is_finite() && **d > 0.0))
        {
            return Err(SurveyError::HoleDiameter { section, value });
        }
        self.hole = Some(diameters.to_vec());
        Ok(self)
    }

    /// The same survey with one hole diameter (m, finite and positive) for
    /// every section.
    pub fn with_hole_diameter(self, diameter: f64) -> Result<Survey, SurveyError> {
        let n = self.arcs.len();
        self.with_hole_diameters(&vec![diameter; n])
    }

    /// Positions and arcs from validated stations: the one place they are
    /// derived. Station `i + 1` is station `i` plus `(L / 2) RF (t_i +
    /// t_{i+1})`.
    fn build(
        stations: Vec<Station>,
        tie_in: [f64; 3],
        hole: Option<Vec<f64>>,
    ) -> Result<Survey, SurveyError> {
        let mut arcs = Vec::with_capacity(stations.len() - 1);
        let mut positions = Vec::with_capacity(stations.len());
        positions.push(tie_in);
        for (section, pair) in stations.windows(2).enumerate() {
            let arc = Arc::new(&pair[0], &pair[1], section)?;
            let t1 = pair[1].tangent();
            let step = scale(add(arc.t0, t1), 0.5 * arc.length * ratio_factor(arc.dogleg));
            let last = *positions.last().expect("the tie-in is pushed first");
            positions.push(add(last, step));
            arcs.push(arc);
        }
        Ok(Survey {
            stations,
            positions,
            arcs,
            hole,
        })
    }

    /// The stations (measured depth in m, angles in radians).
    pub fn stations(&self) -> &[Station] {
        &self.stations
    }

    /// The number of sections (stations − 1).
    pub fn sections(&self) -> usize {
        self.arcs.len()
    }

    /// The position (m, north, east, TVD) of station `index`, `None` past the
    /// last.
    pub fn station_position(&self, index: usize) -> Option<Nev> {
        self.positions.get(index).map(|&p| Nev::from_array(p))
    }

    /// The dogleg angle (rad) of section `index` (stations `index`,
    /// `index + 1`), `None` past the last.
    pub fn dogleg(&self, index: usize) -> Option<f64> {
        self.arcs.get(index).map(|a| a.dogleg)
    }

    /// The hole diameter (m) of section `index`, `None` if the survey has
    /// none or past the last section.
    pub fn hole_diameter(&self, index: usize) -> Option<f64> {
        self.hole.as_ref().and_then(|h| h.get(index).copied())
    }

    /// The measured depths (m) of the first and the last station.
    pub fn range(&self) -> (f64, f64) {
        (
            self.stations[0].measured_depth,
            self.stations[self.stations.len() - 1].measured_depth,
        )
    }

    /// The well path at measured depth `md` (m), within [`Survey::range`]:
    /// on the section's minimum-curvature arc.
    pub fn at(&self, md: f64) -> Result<SurveyPoint, SurveyError> {
        let (first, last) = self.range();
        if !(first..=last).contains(&md) {
            return Err(SurveyError::OutOfRange {
                measured_depth: md,
                first,
                last,
            });
        }
        // The section whose upper station is the last at or above md.
        let section = self
            .stations
            .partition_point(|s| s.measured_depth <= md)
            .saturating_sub(1)
            .min(self.arcs.len() - 1);
        let arc = &self.arcs[section];
        let u = md - self.stations[section].measured_depth;
        let (dr, t) = arc.at(u);
        let position = add(self.positions[section], dr);
        let horizontal = t[0].hypot(t[1]);
        let azimuth = if horizontal > 0.0 {
            t[1].atan2(t[0]).rem_euclid(2.0 * PI)
        } else {
            0.0
        };
        Ok(SurveyPoint {
            measured_depth: md,
            position: Nev::from_array(position),
            tangent: Nev::from_array(t),
            inclination: horizontal.atan2(t[2]),
            azimuth,
            curvature: arc.curvature(),
            section,
            hole_diameter: self.hole_diameter(section),
        })
    }

    /// The same path surveyed more densely: stations added, evenly within
    /// each section, so no section is longer than `max_spacing` (m, finite
    /// and positive), each carrying the direction of the arc there and the
    /// section's hole diameter. Minimum curvature through the added stations
    /// is the same arc, so positions agree with this survey's to rounding.
    pub fn resampled(&self, max_spacing: f64) -> Result<Survey, SurveyError> {
        if !(max_spacing.is_finite() && max_spacing > 0.0) {
            return Err(SurveyError::Spacing { value: max_spacing });
        }
        let mut stations = vec![self.stations[0]];
        let mut hole = self.hole.as_ref().map(|_| Vec::new());
        for (section, arc) in self.arcs.iter().enumerate() {
            let parts = (arc.length / max_spacing).ceil().max(1.0);
            if parts > 1e9 {
                return Err(SurveyError::Spacing { value: max_spacing });
            }
            let parts = parts as usize;
            let top = self.stations[section].measured_depth;
            for k in 1..=parts {
                let station = if k == parts {
                    self.stations[section + 1]
                } else {
                    let u = arc.length * (k as f64 / parts as f64);
                    let (_, t) = arc.at(u);
                    let horizontal = t[0].hypot(t[1]);
                    Station {
                        measured_depth: top + u,
                        inclination: horizontal.atan2(t[2]),
                        azimuth: if horizontal > 0.0 {
                            t[1].atan2(t[0]).rem_euclid(2.0 * PI)
                        } else {
                            self.stations[section].azimuth
                        },
                    }
                };
                stations.push(station);
                if let (Some(h), Some(d)) = (hole.as_mut(), self.hole_diameter(section)) {
                    h.push(d);
                }
            }
        }
        Self::build(stations, self.positions[0], hole)
    }
}

/// A tie-in position with every component finite.
fn check_tie_in(tie_in: Nev) -> Result<(), SurveyError> {
    for (field, value) in [
        ("north", tie_in.north),
        ("east", tie_in.east),
        ("tvd", tie_in.down),
    ] {
        if !value.is_finite() {
            return Err(SurveyError::TieIn { field, value });
        }
    }
    Ok(())
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
