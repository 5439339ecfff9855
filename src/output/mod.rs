//! Writers of solve results: JSON, CSV and VTK (the plots and the batch that
//! writes a run's files together are the `spanrod` command's, in
//! `spanrod-cli`). Every writer renders into memory; [`write_atomic`] puts
//! bytes in place through a temporary file ([`temp_path`]) and a rename, so
//! that a failed write never leaves a partial file.

pub mod csv;
pub mod json;
pub mod table;
pub mod vtk;

use std::path::{Path, PathBuf};

/// The temporary file beside `path`: `.NAME.tmpPID` and `suffix`.
pub fn temp_path(path: &Path, suffix: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    path.with_file_name(format!(".{name}.tmp{}{suffix}", std::process::id()))
}

/// Writes `bytes` to `path` through a temporary file next to it and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(path, "");
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
