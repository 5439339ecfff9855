//! Aligned tables (units in the headers) and the JSON document of a
//! verification run.

use super::Verification;
use super::study::{Orders, Run, STATUS_FAILED, STATUS_OTHER, STATUS_UNCONFIRMED, Study};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

fn sci(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.3e}"))
        .unwrap_or_else(|| "-".to_string())
}

fn label(run: &Run) -> String {
    run.physical.map(|c| c.label()).unwrap_or_default()
}

/// The table of one study's runs.
pub fn runs_table(study: Study, runs: &[Run]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "== {study} ==");
    let _ = writeln!(
        out,
        "{:<26} {:<10} {:<9} {:<8} {:>5} {:<11} {:>5} {:>11} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "case",
        "scheme",
        "kernels",
        "start",
        "n",
        "status",
        "iter",
        "max err (m)",
        "e@10m (m)",
        "e@20m (m)",
        "e@30m (m)",
        "e@40m (m)",
        "time (s)"
    );
    for r in runs {
        let _ = writeln!(
            out,
            "{:<26} {:<10} {:<9} {:<8} {:>5} {:<11} {:>5} {:>11} {:>10} {:>10} {:>10} {:>10} {:>10.3e}",
            label(r),
            r.scheme,
            r.kernels,
            r.start,
            r.n,
            match r.status {
                STATUS_OTHER => "OTHER",
                STATUS_UNCONFIRMED => "UNCONFIRMED",
                STATUS_FAILED => "FAILED",
                _ => "ok",
            },
            r.iterations,
            sci(r.max_error_m),
            sci(r.station_errors[0].error_m),
            sci(r.station_errors[1].error_m),
            sci(r.station_errors[2].error_m),
            sci(r.station_errors[3].error_m),
            r.seconds,
        );
    }
    for r in runs {
        if let Some(e) = &r.equilibrium {
            let _ = writeln!(
                out,
                "  {} {} n = {} ({}): {e}",
                label(r),
                r.scheme,
                r.n,
                r.start
            );
        }
        if let Some(e) = &r.error {
            let _ = writeln!(
                out,
                "  {} {} n = {} ({}) did not converge: {e}",
                label(r),
                r.scheme,
                r.n,
                r.start
            );
        }
    }
    if study == Study::Price {
        let _ = writeln!(
            out,
            "  (time: median wall time of a full warm solve over the repetitions)"
        );
    }
    out
}

/// The table of observed orders.
pub fn orders_table(orders: &[Orders], runs: &[Run]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "== observed order of the maximum position error, between successive meshes =="
    );
    let _ = writeln!(
        out,
        "{:<26} {:<12} {:<10} {:<8} orders (n: ...)",
        "case", "study", "scheme", "start"
    );
    for o in orders {
        let name = runs
            .iter()
            .find(|r| r.case == o.case && r.params == o.params)
            .map(label)
            .unwrap_or_default();
        let list: Vec<String> = o
            .observed_order
            .iter()
            .map(|v| v.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into()))
            .collect();
        let meshes: Vec<String> = o.n.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(
            out,
            "{:<26} {:<12} {:<10} {:<8} {} (n: {})",
            name,
            o.study,
            o.scheme,
            o.start,
            list.join(" "),
            meshes.join(" ")
        );
    }
    out
}

/// A JSON destination, claimed before the run so that a bad path fails at once:
/// the document goes to a temporary file in the same directory, renamed over the
/// destination only when complete (no partial file is ever left at `path`).
pub struct JsonTarget {
    path: PathBuf,
    temp: PathBuf,
    file: Option<std::fs::File>,
}

impl JsonTarget {
    pub fn claim(path: &Path) -> Result<JsonTarget, String> {
        let name = path
            .file_name()
            .ok_or_else(|| format!("--json {}: not a file name", path.display()))?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(format!(
                "--json {}: the directory {} does not exist",
                path.display(),
                dir.display()
            ));
        }
        if path.is_dir() {
            return Err(format!("--json {}: is a directory", path.display()));
        }
        let temp = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = std::fs::File::create(&temp).map_err(|e| {
            format!(
                "--json {}: cannot write in {}: {e}",
                path.display(),
                dir.display()
            )
        })?;
        Ok(JsonTarget {
            path: path.to_path_buf(),
            temp,
            file: Some(file),
        })
    }

    pub fn write(mut self, doc: &Verification) -> Result<(), String> {
        let Some(mut file) = self.file.take() else {
            return Err(format!("--json {}: already written", self.path.display()));
        };
        let text = serde_json::to_string_pretty(doc).map_err(|e| e.to_string())?;
        file.write_all(text.as_bytes())
            .and_then(|_| file.write_all(b"\n"))
            .and_then(|_| file.sync_all())
            .map_err(|e| format!("--json {}: {e}", self.path.display()))?;
        drop(file);
        std::fs::rename(&self.temp, &self.path)
            .map_err(|e| format!("--json {}: {e}", self.path.display()))
    }
}

impl Drop for JsonTarget {
    fn drop(&mut self) {
        // Not renamed (an error, or never written): leave nothing behind.
        if self.temp.exists() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}
