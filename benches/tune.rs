//! Native speed of the default tuning study of paper case 1 (three loops, 200 evaluations each,
//! T = 100 s at 1 ms): wall and CPU time on all cores. `cargo bench --bench tune`.
//!
//! Wall time depends on what else the machine runs; CPU time (user + system, from
//! /proc/self/stat) much less, so both are printed with the load average, and CPU time / cores
//! is what the study takes on an otherwise idle machine.

use rov_sim::config::Scenario;
use rov_sim::tune::{run_parallel, TuneSpec};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// User + system CPU seconds of this process so far (Linux), if readable.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses): utime and stime are 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split(' ').collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ is 100 on Linux
}

fn main() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let jobs = AtomicU64::new(0);
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let tuner = run_parallel(TuneSpec::new(Scenario::paper_case(1)), || {
        jobs.fetch_add(1, Ordering::Relaxed);
    })
    .expect("the default study runs");
    let wall = t0.elapsed().as_secs_f64();
    let cpu = c0.zip(cpu_seconds()).map(|(a, b)| b - a);
    assert!(tuner.is_finished());
    println!(
        "default tuning of case 1 (3 loops × 200 evaluations, T = 100 s): {} jobs on {cores} thread(s)",
        jobs.load(Ordering::Relaxed)
    );
    println!(
        "  wall {wall:.2} s (load average at start: {})",
        load.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
    );
    if let Some(cpu) = cpu {
        println!("  CPU  {cpu:.2} s: {:.2} s of wall time on {cores} otherwise idle core(s)", cpu / cores as f64);
    }
}
