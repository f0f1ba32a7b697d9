//! The library API end to end: load the paper's case 1, change one gain, run it step by step
//! with a progress line, print the metrics table and the status.
//!
//!     cargo run --release --example case1

use rov_sim::config::Scenario;
use rov_sim::control::ControllerConfig;
use rov_sim::report::metrics_table;
use rov_sim::{Simulation, Status};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario = Scenario::preset("case1").expect("case1 is a preset");
    // A teaching variation: the traditional controller with half its switching gain.
    if let ControllerConfig::Traditional(g) = &mut scenario.loops[2].controller {
        g.k5 = [5.0; 3];
    }
    let mut sim = Simulation::new(scenario)?;
    while sim.step(10_000) == Status::Running {
        eprintln!("t = {:5.1} s of {}", sim.time(), sim.scenario().integrator.t_end);
    }
    println!("{}", metrics_table(&sim.metrics()));
    println!("status: {:?}", sim.status());
    Ok(())
}
