//! Wall time of the default robustness map (`docs/default-map.json`: μ 0–1 × a 0–4 on
//! 21 × 21 points, the paper's three loops, 100 s at 1 ms each) on all cores: the figure
//! issue 10's goal (≤ 30 s on 2 cores) is about. `cargo bench --bench sweep`;
//! `SWEEP_THREADS=1` for one core. Also prints the CPU time the runs took (`getrusage`): on a
//! loaded machine wall time says little, while CPU time ÷ cores is what a quiet machine with
//! those cores would need (if the work divides evenly, as 1323 runs on 2 threads do).

use rov_sim::sweep::{run_parallel, spec_from_json, Sweep};
use std::time::Instant;

fn main() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/docs/default-map.json")).expect("docs/default-map.json");
    let t0 = Instant::now();
    let sw = Sweep::new(spec_from_json(&text).expect("valid spec")).expect("valid sweep");
    let setup = t0.elapsed().as_secs_f64();
    let points: Vec<usize> = (0..sw.len()).collect();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = std::env::var("SWEEP_THREADS").ok().and_then(|s| s.parse().ok()).unwrap_or(cores);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let (t0, cpu0) = (Instant::now(), cpu_seconds());
    let rows = pool.install(|| run_parallel(&sw, &points, || {}));
    let secs = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu0;
    let steps = rows.len() as f64 * 1e5;
    println!(
        "default map (docs/default-map.json): {} points × 3 loops = {} runs of 10⁵ RK4 steps on {threads} thread(s): \
         {secs:.1} s ({:.1} runs/s, {:.2} M steps/s; spec checked in {setup:.2} s)",
        sw.len(),
        rows.len(),
        rows.len() as f64 / secs,
        steps / secs / 1e6
    );
    println!(
        "CPU time of the runs: {cpu:.1} s ({:.1} ms per run); ÷ {threads} thread(s) = {:.1} s, the wall time on {threads} idle core(s)",
        cpu / rows.len() as f64 * 1e3,
        cpu / threads as f64
    );
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "load average (1, 5, 15 min) at the end: {}",
        load.split_whitespace().take(3).collect::<Vec<_>>().join(", ")
    );
}

/// User + system CPU seconds of this process so far (all threads).
#[cfg(unix)]
fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(u.ru_utime) + tv(u.ru_stime)
}

/// Not measured off Unix.
#[cfg(not(unix))]
fn cpu_seconds() -> f64 {
    f64::NAN
}
