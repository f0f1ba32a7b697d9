//! Results on disk that are never half-written or mixed with an older run.
//!
//! Every output file is written to a temporary name in its own directory, flushed, synced and
//! then renamed over its final name, so a reader sees either the old file or the new one, never
//! a prefix. A result directory ([`OutputDir`]) stages all its files that way and renames its
//! completion marker (e.g. `metrics.json`) last: a directory without its marker is incomplete.
//!
//! This is the interface the CLI's `run`, `sweep`, `merge` and `tune` write through.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output could not be written: the path and the underlying I/O error.
#[derive(Debug)]
pub struct OutputError {
    pub path: PathBuf,
    pub error: io::Error,
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.error)
    }
}

impl std::error::Error for OutputError {}

fn at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |error| OutputError { path: path.to_path_buf(), error }
}

/// A temporary name beside `path`, unique to this process.
fn temp_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `path` atomically: `write` fills a temporary file beside it, which is synced and
/// renamed over `path`. On any error the temporary file is removed and `path` is untouched.
pub fn write_file_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), OutputError> {
    let tmp = stage_file(path, write)?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        at(path)(e)
    })
}

/// Writes a temporary file for `path` and returns its name; removes it on error.
fn stage_file(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<PathBuf, OutputError> {
    let tmp = temp_name(path);
    let result = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        write(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(at(path)(e))
        }
    }
}

/// A result directory being written: files are staged under temporary names and appear under
/// their own names only at [`OutputDir::commit`], the marker last.
pub struct OutputDir {
    dir: PathBuf,
    staged: Vec<(PathBuf, PathBuf)>,
}

impl OutputDir {
    /// Opens `dir` (created if missing) for writing one result.
    pub fn open(dir: &Path) -> Result<Self, OutputError> {
        fs::create_dir_all(dir).map_err(at(dir))?;
        Ok(Self { dir: dir.to_path_buf(), staged: Vec::new() })
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Stages the file `name` (a plain file name, no directories), filled by `write`.
    pub fn stage(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        let path = self.dir.join(name);
        let tmp = stage_file(&path, write)?;
        self.staged.push((tmp, path));
        Ok(())
    }

    /// Renames every staged file into place, `marker` (which must have been staged) last, and
    /// returns the final paths in the order they were staged.
    pub fn commit(mut self, marker: &str) -> Result<Vec<PathBuf>, OutputError> {
        let marker_path = self.dir.join(marker);
        // The old marker goes first: from here until the new one lands the directory says
        // "incomplete" rather than pairing an old marker with new files.
        match fs::remove_file(&marker_path) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(at(&marker_path)(e)),
        }
        if !self.staged.iter().any(|(_, p)| *p == marker_path) {
            let error = io::Error::new(io::ErrorKind::InvalidInput, "the completion marker was never staged");
            return Err(OutputError { path: marker_path, error });
        }
        let is_marker = |i: &usize| self.staged[*i].1 == marker_path;
        let order: Vec<usize> =
            (0..self.staged.len()).filter(|i| !is_marker(i)).chain((0..self.staged.len()).filter(is_marker)).collect();
        for i in order {
            let (tmp, path) = &self.staged[i];
            fs::rename(tmp, path).map_err(at(path))?;
        }
        Ok(self.staged.drain(..).map(|(_, p)| p).collect())
    }
}

impl Drop for OutputDir {
    /// An uncommitted result leaves nothing behind.
    fn drop(&mut self) {
        for (tmp, _) in &self.staged {
            let _ = fs::remove_file(tmp);
        }
    }
}
