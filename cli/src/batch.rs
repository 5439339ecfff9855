//! A run's output files, written together at its end.

use crate::plot::picture::Picture;
use spanrod::output::temp_path;
use std::path::{Path, PathBuf};

/// The files of one run, put in place together. Each is first written to a
/// temporary file in its target's directory ([`Batch::bytes`],
/// [`Batch::picture`]); [`Batch::commit`] then renames them all into place.
/// A batch dropped without a commit (an error on the way) removes its
/// temporary files and the directories it created.
///
/// The renames are the only step that can leave some files written and not
/// others: a rename within one directory fails only if the directory changed
/// since the run checked it.
#[derive(Debug, Default)]
pub struct Batch {
    /// (temporary file, target), in the order given.
    staged: Vec<(PathBuf, PathBuf)>,
    /// Directories this batch created, outermost first.
    created: Vec<PathBuf>,
}

impl Batch {
    pub fn new() -> Batch {
        Batch::default()
    }

    /// Creates `dir` and its missing ancestors; they are removed again if the
    /// batch is dropped without a commit.
    pub fn create_dir_all(&mut self, dir: &Path) -> std::io::Result<()> {
        let mut missing = vec![];
        let mut d = dir;
        while !d.as_os_str().is_empty() && !d.exists() {
            missing.push(d.to_path_buf());
            match d.parent() {
                Some(p) => d = p,
                None => break,
            }
        }
        for m in missing.into_iter().rev() {
            std::fs::create_dir(&m)?;
            self.created.push(m);
        }
        Ok(())
    }

    /// Stages `bytes` for `path`. The error names the path.
    pub fn bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<(), String> {
        let tmp = temp_path(path, "");
        self.staged.push((tmp.clone(), path.to_path_buf()));
        std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Stages `picture` for `path`. The error names the path.
    pub fn picture(&mut self, path: &Path, picture: &Picture) -> Result<(), String> {
        // The PNG encoder picks the format by the extension: keep `.png` last.
        let suffix = match picture {
            Picture::Svg(_) => "",
            Picture::Png { .. } => ".png",
        };
        let tmp = temp_path(path, suffix);
        self.staged.push((tmp.clone(), path.to_path_buf()));
        picture
            .write_unstaged(&tmp)
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Renames every staged file into place; returns the targets in order.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, String> {
        let staged = std::mem::take(&mut self.staged);
        for (i, (tmp, path)) in staged.iter().enumerate() {
            if let Err(e) = std::fs::rename(tmp, path) {
                for (t, _) in &staged[i..] {
                    let _ = std::fs::remove_file(t);
                }
                if i > 0 {
                    // Files are in place in the directories created.
                    self.created.clear();
                }
                return Err(format!("{}: {e}", path.display()));
            }
        }
        self.created.clear();
        Ok(staged.into_iter().map(|(_, p)| p).collect())
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        for (tmp, _) in &self.staged {
            let _ = std::fs::remove_file(tmp);
        }
        for d in self.created.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
}
