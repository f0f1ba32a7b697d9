//! Native sweep throughput: runs (loop × grid point) per second on all cores and on one, for
//! the page's default map settings (μ from 0 to 1, a from 0 to 4, the paper's three loops,
//! 100 s at 1 ms) on a 5 × 5 grid. `cargo bench --bench sweep`.

use rov_sim::config::Scenario;
use rov_sim::sweep::{run_parallel, Axis, AxisValues, Span, Sweep, SweepSpec};
use std::time::Instant;

fn main() {
    let spec = SweepSpec {
        base: Scenario::paper_case(1),
        axes: vec![
            Axis {
                path: "plant.model_error".into(),
                values: AxisValues::Linspace(Span { start: 0.0, stop: 1.0, num: 5 }),
            },
            Axis {
                path: "disturbance.scale".into(),
                values: AxisValues::Linspace(Span { start: 0.0, stop: 4.0, num: 5 }),
            },
        ],
        loops: None,
        metrics: Some(vec!["max_abs_error_ss".into()]),
    };
    let sw = Sweep::new(spec).expect("valid spec");
    let points: Vec<usize> = (0..sw.len()).collect();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    for threads in [cores, 1] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
        let t0 = Instant::now();
        let rows = pool.install(|| run_parallel(&sw, &points, || {}));
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "{threads} thread(s): {} runs ({} points × 3 loops, 10⁵ RK4 steps each) in {secs:.2} s = {:.1} runs/s, {:.2} M steps/s",
            rows.len(),
            sw.len(),
            rows.len() as f64 / secs,
            rows.len() as f64 * 1e5 / secs / 1e6
        );
    }
}
