//! `rov-sim`: the command-line face of the core. Parses arguments, calls the library, prints.
//! Exit codes: 0 done, 1 I/O error, 2 bad input, 3 a loop diverged (results still written).

use clap::{Parser, Subcommand, ValueEnum};
use rov_sim::claims;
use rov_sim::config::{self, Scenario};
use rov_sim::control::Compensation;
use rov_sim::report;
use rov_sim::{SimOptions, Simulation, Status};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "rov-sim", version, about = "Underwater-vehicle trajectory tracking: FTDO + command-filtered backstepping SMC (Luo et al. 2023, DOI 10.3404/j.issn.1672-7649.2023.24.020)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Reading {
    /// Eq 20 as printed: φ' = 0 while ‖φ‖ < δ (default).
    Literal,
    /// φ' = −ρ2 φ + e_f while ‖φ‖ < δ.
    Active,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's three loops for a case; print their metrics and the claims check.
    Compare {
        /// Paper case: 1 (μ = 0.1, a = 1) or 2 (μ = 0.4, a = 2).
        #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2))]
        case: u8,
        /// Print the metrics and claims as JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Reading of the compensation system eq 20 (SPEC 7.4).
        #[arg(long, value_enum, default_value = "literal")]
        compensation: Reading,
    },
    /// Run a scenario file; write DIR/<loop-id>.csv per loop and DIR/metrics.json.
    Run {
        /// Scenario JSON (see `rov-sim preset case1`).
        #[arg(long)]
        config: PathBuf,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Keep every K-th step in the CSVs (1 keeps every step); overrides recorder.every.
        #[arg(long)]
        every: Option<u64>,
    },
    /// Print a preset scenario as JSON, for editing.
    Preset {
        /// One of: case1, case2, figure_eight, line.
        name: String,
    },
}

fn bad_input(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("rov-sim: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Compare { case, json, compensation } => {
            let reading = match compensation {
                Reading::Literal => Compensation::Literal,
                Reading::Active => Compensation::Active,
            };
            let r = claims::check(case, reading);
            if json {
                println!("{}", serde_json::to_string_pretty(&r).expect("serialisable"));
            } else {
                let s = claims::case_scenario(case, reading);
                println!("{} — {} dt = {} s, T = {} s\n", s.name, s.integrator.method.label(), s.integrator.dt, s.integrator.t_end);
                println!("{}", report::metrics_table(if case == 1 { &r.case1 } else { &r.case2 }));
                print!("{}", report::claims_text(&r));
            }
            ExitCode::SUCCESS
        }
        Command::Run { config, out, every } => {
            let text = match std::fs::read_to_string(&config) {
                Ok(t) => t,
                Err(e) => return bad_input(format!("cannot read {}: {e}", config.display())),
            };
            let mut scenario = match config::from_json(&text) {
                Ok(s) => s,
                Err(e) => return bad_input(format!("{}: {e}", config.display())),
            };
            if let Some(k) = every {
                scenario.recorder.every = k;
            }
            let mut sim = match Simulation::with_options(scenario, SimOptions { record: true }) {
                Ok(s) => s,
                Err(e) => return bad_input(format!("{}: {e}", config.display())),
            };
            for w in sim.warnings() {
                eprintln!("rov-sim: warning: {w}");
            }
            let status = sim.run();
            match report::write_outputs(&sim, &out) {
                Ok(files) => {
                    for f in files {
                        println!("wrote {}", f.display());
                    }
                }
                Err(e) => {
                    eprintln!("rov-sim: writing {}: {e}", out.display());
                    return ExitCode::from(1);
                }
            }
            println!("{}", report::metrics_table(&sim.metrics()));
            match status {
                Status::Diverged { t, cause } => {
                    eprintln!("rov-sim: diverged at t = {t} s: {cause}");
                    ExitCode::from(3)
                }
                _ => ExitCode::SUCCESS,
            }
        }
        Command::Preset { name } => match Scenario::preset(&name) {
            Some(s) => {
                println!("{}", s.to_json());
                ExitCode::SUCCESS
            }
            None => bad_input(format!("unknown preset {name:?}; choose one of {}", Scenario::PRESETS.join(", "))),
        },
    }
}
