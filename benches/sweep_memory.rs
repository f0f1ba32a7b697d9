//! Peak memory of `rov-sim sweep` against grid size: the largest resident set of the process
//! for sweeps of 10³ to 10⁶ points (the paper's three loops, 2 RK4 steps each, so the grid and
//! not the runs sets the size), and the time each took. Streaming rows to the CSV keeps it
//! flat; before, every row was kept until the end (about 6.6 KB per point).
//! `cargo bench --bench sweep_memory` (`ROV_SIM_BIN` to measure another build, `POINTS` to
//! choose the sizes, e.g. `POINTS=1000,10000`).

use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let bin =
        std::env::var_os("ROV_SIM_BIN").map(PathBuf::from).unwrap_or_else(|| env!("CARGO_BIN_EXE_rov-sim").into());
    let sizes: Vec<u64> = std::env::var("POINTS")
        .unwrap_or_else(|_| "1000,10000,100000,1000000".into())
        .split(',')
        .map(|s| s.trim().parse().expect("POINTS: comma-separated whole numbers"))
        .collect();
    let dir = std::env::temp_dir().join(format!("rov-sim-sweep-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("rov-sim sweep, paper loops × 2 RK4 steps per point, {cores} threads: {}", bin.display());
    println!("{:>9}  {:>9}  {:>12}  {:>15}", "points", "seconds", "max RSS MiB", "RSS bytes/point");
    for n in sizes {
        // A square grid (or as near as the size allows).
        let a = (n as f64).sqrt().round() as u64;
        let (a, b) = if a * a == n { (a, a) } else { (n / 10, 10) };
        let spec = format!(
            r#"{{"base": {base}, "axes": [{{"path": "plant.model_error", "values": {{"linspace": {{"start": 0, "stop": 1, "num": {a}}}}}}},
                {{"path": "disturbance.scale", "values": {{"linspace": {{"start": 0, "stop": 4, "num": {b}}}}}}}], "metrics": ["max_abs_error_ss", "iae"]}}"#,
            base = tiny_base()
        );
        let spec_path = dir.join("spec.json");
        std::fs::write(&spec_path, spec).unwrap();
        let out = dir.join("out.csv");
        let _ = std::fs::remove_file(&out);
        let t0 = Instant::now();
        // Reaped by wait4 (below), which also gives its peak memory.
        #[allow(clippy::zombie_processes)]
        let child = std::process::Command::new(&bin)
            .args(["sweep", "--quiet", "--spec"])
            .arg(&spec_path)
            .arg("--out")
            .arg(&out)
            .spawn()
            .expect("rov-sim runs");
        let (ok, max_rss_kib) = wait_rss(child.id());
        let secs = t0.elapsed().as_secs_f64();
        assert!(ok, "the sweep of {n} points failed");
        let rss = max_rss_kib as f64 * 1024.0;
        println!("{n:>9}  {secs:>9.2}  {:>12.1}  {:>15.1}", rss / (1 << 20) as f64, rss / n as f64);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn tiny_base() -> String {
    let mut s = rov_sim::Scenario::paper_case(1);
    s.integrator.dt = 0.01;
    s.integrator.t_end = 0.02;
    serde_json::to_string(&s).unwrap()
}

/// Waits for the child and returns (success, its peak resident set in KiB).
fn wait_rss(pid: u32) -> (bool, i64) {
    let mut status = 0;
    // SAFETY: wait4 on our own child, writing into local values.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(pid as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(r, pid as libc::pid_t, "wait4");
    (libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0, usage.ru_maxrss)
}
