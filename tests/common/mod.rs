//! Helpers of the CLI tests. `ROV_SIM_BIN` runs them against another build of the binary
//! (e.g. an older commit's, to see a defect test fail before its fix).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output};
use std::time::{Duration, Instant};

pub fn bin_path() -> PathBuf {
    std::env::var_os("ROV_SIM_BIN").map(PathBuf::from).unwrap_or_else(|| env!("CARGO_BIN_EXE_rov-sim").into())
}

pub fn bin() -> Command {
    Command::new(bin_path())
}

/// `rov-sim ARGS` under a shell `ulimit` (e.g. `-f 200`: files of at most 200 KiB; `-v N`:
/// N KiB of address space).
pub fn bin_limited(limit: &str) -> Command {
    let mut c = Command::new("bash");
    c.arg("-c").arg(format!("ulimit {limit} && exec \"$0\" \"$@\"")).arg(bin_path());
    c
}

/// A fresh directory for one test, removed when the test passes (a full-length run leaves
/// ~200 MB), kept when it fails so that its files can be looked at.
pub struct TmpDir(PathBuf);

impl std::ops::Deref for TmpDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TmpDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TmpDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

pub fn tmpdir(name: &str) -> TmpDir {
    let d = std::env::temp_dir().join(format!("rov-sim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    TmpDir(d)
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Waits for `child` at most `limit`; kills it (and fails) if it runs longer.
pub fn wait_at_most(child: &mut Child, limit: Duration, what: &str) -> ExitStatus {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what}: still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Polls `cond` every 2 ms for at most `limit`.
pub fn wait_for(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    false
}

/// SIGKILL, as `kill -9`.
pub fn kill9(child: &mut Child) {
    child.kill().unwrap();
    let _ = child.wait();
}

/// Every entry of `dir` with its bytes (symlinks as "-> target").
pub fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            let meta = std::fs::symlink_metadata(e.path()).unwrap();
            let bytes = if meta.file_type().is_symlink() {
                format!("-> {}", std::fs::read_link(e.path()).unwrap().display()).into_bytes()
            } else {
                std::fs::read(e.path()).unwrap_or_default()
            };
            (name, bytes)
        })
        .collect();
    v.sort();
    v
}

pub fn names(dir: &Path) -> Vec<String> {
    snapshot(dir).into_iter().map(|(n, _)| n).collect()
}
