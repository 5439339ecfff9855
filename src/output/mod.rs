//! Writers of solve results: JSON, CSV and VTK (the plots are the `spanrod`
//! command's, in `spanrod-cli`). Every writer renders into memory;
//! [`write_atomic`] puts the bytes in place through a temporary file and a
//! rename, so that a failed run never leaves a partial file.

pub mod csv;
pub mod json;
pub mod table;
pub mod vtk;

use std::path::Path;

/// Writes `bytes` to `path` through a temporary file next to it and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
