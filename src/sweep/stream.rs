//! A sweep (or one shard of it) written to its CSV file as it runs: rows in grid order as
//! points finish ([`super::run::run_ordered`]), into `NAME.partial` (see
//! [`crate::output::StreamFile`]), renamed to `NAME` when the last point is written. The bytes
//! are those of the whole CSV built at once. A run that stopped — killed, out of disk, out of
//! time on a cluster — leaves the partial; run again with `resume` to skip the points it holds.
//! A partial of another spec or shard is refused.

use super::run::{check_partial, default_window, run_ordered};
use super::Sweep;
use crate::config::ConfigError;
use crate::output::{OutputError, StreamFile};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a sweep's CSV was not written.
#[derive(Debug)]
pub enum StreamError {
    /// Writing failed (disk full, file too large, …), or the output is locked by another
    /// process ([`OutputError::is_busy`]). The partial output stays for a resume.
    Output(OutputError),
    /// The partial output found is not one of this sweep and shard, or was left by a run
    /// that was not asked to resume (`path`: the partial).
    Partial { path: PathBuf, message: String },
    /// A point could not run (out of range: a bug, or a sweep changed meanwhile).
    Point(ConfigError),
}

impl std::fmt::Display for StreamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StreamError::Output(e) => write!(f, "{e}"),
            StreamError::Partial { path, message } => write!(f, "{}: {message}", path.display()),
            StreamError::Point(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for StreamError {}

impl From<ConfigError> for StreamError {
    fn from(e: ConfigError) -> Self {
        StreamError::Point(e)
    }
}

impl From<OutputError> for StreamError {
    fn from(e: OutputError) -> Self {
        StreamError::Output(e)
    }
}

/// Where a streamed sweep stands, for progress reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Points of the shard written so far (resumed ones included).
    pub done: usize,
    /// Points of the shard.
    pub total: usize,
    /// Points found in the partial output at the start.
    pub resumed: usize,
}

/// What was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StreamSummary {
    pub path: PathBuf,
    /// Points of the shard, and how many of them were already in the partial output.
    pub points: usize,
    pub resumed: usize,
    pub rows: usize,
}

/// The identity a partial output records: the spec (base expanded) and the shard, so that
/// only the same sweep and shard may resume it.
pub fn identity(sw: &Sweep, shard: (usize, usize)) -> String {
    let spec = serde_json::to_string(sw.spec()).expect("a spec serialises");
    format!("rov-sim sweep partial v1\nshard {}/{}\n{spec}\n", shard.0, shard.1)
}

/// Runs shard `(k, n)` of `sw` on `threads` threads into the CSV `path`. With `resume`, a
/// partial output of the same sweep and shard is continued; without, one is refused (it may
/// hold hours of work). `progress` is called once at the start and after every point.
pub fn write_csv(
    sw: &Sweep,
    shard: (usize, usize),
    path: &Path,
    threads: usize,
    resume: bool,
    mut progress: impl FnMut(Progress),
) -> Result<StreamSummary, StreamError> {
    let (k, n) = (shard.0, shard.1.max(1));
    let total = sw.shard_len(k, n);
    let id = identity(sw, (k, n));
    let (mut out, partial) = if resume {
        StreamFile::resume(path, &id).map_err(|e| partial_error(path, e))?
    } else {
        (StreamFile::create(path, &id).map_err(|e| partial_error(path, e))?, None)
    };
    let point = |j: usize| k + j * n;
    let mut done = 0;
    let mut header_written = false;
    if let Some(r) = partial {
        let p = check_partial(sw, point, total, r).map_err(|m| StreamError::Partial {
            path: out.partial().to_path_buf(),
            message: format!("{m}: it is not a partial output of this sweep and shard"),
        })?;
        out.keep(p.bytes)?;
        done = p.points;
        header_written = p.bytes > 0;
    }
    let partial_path = out.partial().to_path_buf();
    let write_err = |e: std::io::Error| OutputError { path: partial_path.clone(), error: e };
    if !header_written {
        let h = sw.csv_header() + "\n";
        out.writer().write_all(h.as_bytes()).map_err(write_err)?;
    }
    let resumed = done;
    progress(Progress { done, total, resumed });
    let mut rows = resumed * sw.loop_ids().len();
    run_ordered(
        sw,
        |j| point(resumed + j),
        total - resumed,
        threads,
        default_window(threads),
        |_, point_rows| {
            for r in &point_rows {
                let line = sw.csv_line(r) + "\n";
                out.writer().write_all(line.as_bytes()).map_err(write_err)?;
            }
            // A kill loses at most the points in flight.
            out.flush()?;
            rows += point_rows.len();
            done += 1;
            progress(Progress { done, total, resumed });
            Ok::<(), StreamError>(())
        },
    )?;
    let path = out.commit()?;
    Ok(StreamSummary { path, points: total, resumed, rows })
}

fn partial_error(path: &Path, e: OutputError) -> StreamError {
    use std::io::ErrorKind::{AlreadyExists, InvalidData};
    match e.error.kind() {
        AlreadyExists | InvalidData if !e.is_busy() => {
            StreamError::Partial { path: StreamFile::partial_path(path), message: e.error.to_string() }
        }
        _ => StreamError::Output(e),
    }
}
