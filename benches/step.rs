//! ns per RK4 step of each of the paper's three loops (case 1, 100 s at 1 ms, metrics only).
//! Prints the best of several repetitions: `cargo bench --bench step`; `BENCH_REPS=n` sets
//! the repetitions, `BENCH_LOOP=<id>` runs one loop only.

use rov_sim::config::Scenario;
use rov_sim::{SimOptions, Simulation};
use std::time::Instant;

fn main() {
    let reps: usize = std::env::var("BENCH_REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(7);
    // BENCH_LOOP=<id> times one loop only (e.g. for an instruction count under callgrind).
    let only = std::env::var("BENCH_LOOP").ok();
    let base = Scenario::paper_case(1);
    println!("ns per RK4 step, case 1, {} steps per run, best of {reps}", base.integrator.steps());
    let mut json = Vec::new();
    for l in base.loops.iter().filter(|l| only.as_ref().is_none_or(|id| *id == l.id)) {
        let mut s = base.clone();
        s.loops = vec![l.clone()];
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let mut sim = Simulation::with_options(s.clone(), SimOptions { record: false }).unwrap();
            let t0 = Instant::now();
            sim.run();
            let ns = t0.elapsed().as_secs_f64() * 1e9 / sim.total_steps() as f64;
            best = best.min(ns);
        }
        println!("  {:<18} {:>7.1} ns/step", l.id, best);
        json.push(format!("\"{}\": {:.1}", l.id, best));
    }
    println!("json: {{{}}}", json.join(", "));
}
