//! The output paths of a run, checked before anything is solved: every file's
//! directory exists and is writable, no path is a directory, no two outputs
//! share a path, and none is the scene file. A `--plots` directory may be
//! missing (it is created, with its missing ancestors, when the files are
//! written), but the nearest directory that exists must be writable.

use std::path::{Path, PathBuf};

/// One output flag and its path.
pub struct Target<'a> {
    /// The flag as typed, `--csv`.
    pub flag: &'static str,
    pub path: &'a Path,
    /// `Some(names)`: the path is a directory that will hold these files
    /// (`--plots`); `None`: the path is a file.
    pub files: Option<Vec<String>>,
}

impl<'a> Target<'a> {
    pub fn file(flag: &'static str, path: &'a Path) -> Target<'a> {
        Target {
            flag,
            path,
            files: None,
        }
    }

    pub fn dir(flag: &'static str, path: &'a Path, files: Vec<String>) -> Target<'a> {
        Target {
            flag,
            path,
            files: Some(files),
        }
    }
}

/// The directory a relative file name lives in: its parent, or `.`.
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Whether a file can be created in `dir`: creates and removes a probe file.
fn writable(dir: &Path) -> std::io::Result<()> {
    let probe = dir.join(format!(".spanrod-probe{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)?;
    std::fs::remove_file(&probe)
}

/// `path` with its longest existing prefix made canonical, to compare paths
/// written differently (`out.csv`, `./out.csv`, `dir/../out.csv`).
fn identity(path: &Path) -> PathBuf {
    let mut head = path.to_path_buf();
    let mut tail = vec![];
    loop {
        if let Ok(c) = head.canonicalize() {
            return tail.into_iter().rev().fold(c, |p, part| p.join(part));
        }
        match (head.file_name().map(|n| n.to_os_string()), head.parent()) {
            (Some(name), Some(up)) => {
                tail.push(name);
                head = if up.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    up.to_path_buf()
                };
            }
            _ => return path.to_path_buf(),
        }
    }
}

/// Checks the outputs of a run (on `scene`, the input file, if it has one);
/// the error names the flag, the path and the rule.
pub fn check(scene: Option<&Path>, targets: &[Target]) -> Result<(), String> {
    let mut files: Vec<(PathBuf, String)> = vec![];
    for t in targets {
        let shown = format!("{} {}", t.flag, t.path.display());
        match &t.files {
            None => {
                if t.path.is_dir() || t.path.file_name().is_none() {
                    return Err(format!(
                        "{shown}: is a directory; this output is a file (give a file path)"
                    ));
                }
                let dir = parent(t.path);
                if !dir.is_dir() {
                    return Err(format!(
                        "{shown}: the directory {} does not exist (the directory of an output file must exist; it is not created)",
                        dir.display()
                    ));
                }
                writable(dir).map_err(|e| {
                    format!(
                        "{shown}: cannot create a file in {} ({e}); an output's directory must be writable",
                        dir.display()
                    )
                })?;
                files.push((identity(t.path), shown));
            }
            Some(names) => {
                if t.path.exists() && !t.path.is_dir() {
                    return Err(format!("{shown}: exists and is not a directory"));
                }
                // The nearest ancestor that exists: the directories below it
                // are created.
                let mut existing = t.path;
                while !existing.exists() && parent(existing) != existing {
                    existing = parent(existing);
                }
                if !existing.is_dir() {
                    return Err(format!(
                        "{shown}: {} is not a directory, so the plot directory cannot be created in it",
                        existing.display()
                    ));
                }
                writable(existing).map_err(|e| {
                    format!(
                        "{shown}: cannot create files in {} ({e}); the directory must be writable",
                        existing.display()
                    )
                })?;
                for name in names {
                    files.push((
                        identity(&t.path.join(name)),
                        format!("{shown} (its {name})"),
                    ));
                }
            }
        }
    }
    let input = scene.map(identity);
    for (i, (path, shown)) in files.iter().enumerate() {
        if input.as_ref() == Some(path) {
            return Err(format!(
                "{shown}: is the scene file; an output must not overwrite its input"
            ));
        }
        if let Some((_, first)) = files[..i].iter().find(|(p, _)| p == path) {
            return Err(format!(
                "{first} and {shown}: the same file; every output needs a path of its own"
            ));
        }
    }
    Ok(())
}
