//! Meshes: a number of equal elements, a target element length, and grading
//! toward the ends (geometric growth from a short end element), with element
//! boundaries at every segment boundary.

use super::error::{SceneError, show};
use super::read::Table;

/// Which ends a graded mesh refines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Toward {
    /// Graded toward both ends (`graded_toward = "both"`).
    Both,
    /// Graded toward P0 only (`"p0"`).
    P0,
    /// Graded toward PL only (`"pl"`).
    PL,
}

/// The mesh a scene asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mesh {
    /// Interior element length (m).
    pub element_length: f64,
    /// Grading: the end element's length (m), the growth ratio, and the ends.
    pub grading: Option<(f64, f64, Toward)>,
}

impl Mesh {
    /// Reads `elements` or `element_length`, and the optional grading keys, from
    /// the `[rod]` table.
    pub fn read(t: &Table, length: f64) -> Result<Mesh, SceneError> {
        let element_length = match (t.integer("elements")?, t.positive("element_length", "m")?) {
            (Some(_), Some(_)) => {
                return Err(SceneError::new(
                    t.path("element_length"),
                    "give elements or element_length, not both",
                ));
            }
            (Some(n), None) => {
                if !(1..=1_000_000).contains(&n) {
                    return Err(SceneError::new(
                        t.path("elements"),
                        format!("{n} must be an integer from 1 to 1000000"),
                    ));
                }
                length / n as f64
            }
            (None, Some(h)) => h.min(length),
            (None, None) => {
                return Err(SceneError::new(
                    t.path("elements"),
                    "missing: give elements (a count) or element_length (m)",
                ));
            }
        };
        let grading = match t.positive("end_element_length", "m")? {
            None => {
                for k in ["growth", "graded_toward"] {
                    if t.has(k) {
                        return Err(SceneError::new(
                            t.path(k),
                            "only meaningful with end_element_length (m)",
                        ));
                    }
                }
                None
            }
            Some(h0) => {
                if h0 > element_length {
                    return Err(SceneError::new(
                        t.path("end_element_length"),
                        format!(
                            "{} must not exceed the interior element length {} (m)",
                            show(h0),
                            show(element_length)
                        ),
                    ));
                }
                let growth = t.real("growth")?.unwrap_or(1.2);
                if !(growth > 1.0 && growth <= 4.0) {
                    return Err(SceneError::new(
                        t.path("growth"),
                        format!("{} must lie in (1, 4]", show(growth)),
                    ));
                }
                let toward = match t.string("graded_toward")? {
                    None | Some("both") => Toward::Both,
                    Some("p0") => Toward::P0,
                    Some("pl") => Toward::PL,
                    Some(other) => {
                        return Err(SceneError::new(
                            t.path("graded_toward"),
                            format!("\"{other}\" is not an end: expected both, p0 or pl"),
                        ));
                    }
                };
                Some((h0, growth, toward))
            }
        };
        // Bound the element count before any allocation: a typo in a length
        // must be an error, not an out-of-memory abort.
        let smallest = grading.map_or(element_length, |(h0, _, _)| h0);
        let count = length / smallest;
        if count.is_nan() || count > 1_000_000.0 {
            let key = if grading.is_some() {
                "end_element_length"
            } else if t.has("element_length") {
                "element_length"
            } else {
                "elements"
            };
            return Err(SceneError::new(
                t.path(key),
                format!(
                    "gives {count:.3e} elements over the rod's {} m: at most 1000000",
                    if length.abs() < 1e9 {
                        show(length)
                    } else {
                        format!("{length:e}")
                    }
                ),
            ));
        }
        Ok(Mesh {
            element_length,
            grading,
        })
    }

    /// Element lengths for a rod of `length`, split at every `boundaries` value
    /// (arc lengths strictly inside the rod).
    pub fn lengths(&self, length: f64, boundaries: &[f64]) -> Vec<f64> {
        let h = self.element_length;
        // Node positions of the global mesh.
        let mut nodes = vec![0.0];
        match self.grading {
            None => {
                let n = (length / h - 1e-9).ceil().max(1.0) as usize;
                for i in 1..=n {
                    nodes.push(length * i as f64 / n as f64);
                }
            }
            Some((h0, growth, toward)) => {
                // Graded run from one end: h0, h0 g, ... up to h.
                let mut run = vec![];
                let mut hk = h0;
                while hk < h {
                    run.push(hk);
                    hk *= growth;
                }
                let run_sum: f64 = run.iter().sum();
                let ends = if toward == Toward::Both { 2.0 } else { 1.0 };
                let (run, interior_len) = if ends * run_sum >= length {
                    // The rod is too short for full runs: grade throughout.
                    let scale = length / (ends * run_sum);
                    (run.iter().map(|v| v * scale).collect::<Vec<_>>(), 0.0)
                } else {
                    (run, length - ends * run_sum)
                };
                let n_mid = if interior_len > 0.0 {
                    (interior_len / h - 1e-9).ceil().max(1.0) as usize
                } else {
                    0
                };
                let mut lengths = vec![];
                if toward != Toward::PL {
                    lengths.extend(run.iter().copied());
                }
                lengths.extend(std::iter::repeat_n(
                    interior_len / n_mid.max(1) as f64,
                    n_mid,
                ));
                if toward != Toward::P0 {
                    lengths.extend(run.iter().rev().copied());
                }
                let mut s = 0.0;
                for l in lengths {
                    s += l;
                    nodes.push(s);
                }
                let last = nodes.len() - 1;
                nodes[last] = length;
            }
        }
        // Split elements at the segment boundaries (drop slivers below 1e-9 L).
        for &b in boundaries {
            let tol = 1e-9 * length;
            if nodes.iter().all(|&s| (s - b).abs() > tol) {
                nodes.push(b);
            }
        }
        nodes.sort_by(f64::total_cmp);
        nodes.windows(2).map(|w| w[1] - w[0]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_graded_and_split() {
        let m = Mesh {
            element_length: 1.0,
            grading: None,
        };
        let l = m.lengths(10.0, &[2.5]);
        assert_eq!(l.len(), 11);
        assert!((l.iter().sum::<f64>() - 10.0).abs() < 1e-12);
        let g = Mesh {
            element_length: 1.0,
            grading: Some((0.1, 1.5, Toward::Both)),
        };
        let l = g.lengths(20.0, &[]);
        assert!((l[0] - 0.1).abs() < 1e-12 && (l[l.len() - 1] - 0.1).abs() < 1e-12);
        assert!((l.iter().sum::<f64>() - 20.0).abs() < 1e-12);
        assert!(l.iter().all(|&h| h <= 1.0 + 1e-12));
    }
}
