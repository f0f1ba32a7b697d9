//! `rov-sim`: the command-line face of the core. Parses arguments, calls the library, prints.
//! Exit codes: 0 done, 1 I/O error, 2 bad input, 3 a loop diverged (results still written),
//! 4 `tune` found no feasible gains for some loop (results still written, saying so).

use clap::{Parser, Subcommand, ValueEnum};
use rov_sim::claims;
use rov_sim::config::{self, Scenario};
use rov_sim::control::Compensation;
use rov_sim::report;
use rov_sim::sweep;
use rov_sim::tune;
use rov_sim::{SimOptions, Simulation, Status};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "rov-sim",
    version,
    about = "Underwater-vehicle trajectory tracking: FTDO + command-filtered backstepping SMC (Luo et al. 2023, DOI 10.3404/j.issn.1672-7649.2023.24.020)"
)]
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
    /// Run a parameter sweep on all cores; write one CSV row per grid point and loop.
    Sweep {
        /// Sweep spec JSON: {"base": scenario or preset name, "axes": [{"path", "values"}], "loops"?, "metrics"?}.
        #[arg(long)]
        spec: PathBuf,
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
        /// Run only shard I of N (round-robin over grid points), e.g. 0/4; join with `merge`.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Join sweep shard CSVs into one, in grid order, checking that no point is missing.
    Merge {
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
        /// The sweep spec, to check the number of points (recommended).
        #[arg(long)]
        spec: Option<PathBuf>,
        /// Shard CSVs written by `sweep --shard`.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Tune every loop's gains to one objective at equal effort; write DIR/tuned.json (the
    /// scenario with the tuned gains) and DIR/tune.json (the study and the claims re-checked).
    Tune {
        /// Base scenario: a preset name (case1, case2, figure_eight, line) or a scenario file.
        #[arg(long)]
        base: Option<String>,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Tune spec JSON (base, objective, budget, evaluations, seed, particles, tolerance,
        /// gains); the options below override its fields.
        #[arg(long)]
        spec: Option<PathBuf>,
        /// What to minimise: itae (default), iae or ss_max.
        #[arg(long, value_enum)]
        objective: Option<ObjectiveArg>,
        /// Effort budget F: ∫‖τ‖²dt ≤ F × that of the base's first loop (default 1).
        #[arg(long, allow_negative_numbers = true)]
        budget: Option<f64>,
        /// Evaluations per loop (default 200).
        #[arg(long)]
        evals: Option<u32>,
        /// Seed of the search (default 0).
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads (default: all cores); the results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Print a preset scenario as JSON, for editing.
    Preset {
        /// One of: case1, case2, figure_eight, line.
        name: String,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum ObjectiveArg {
    Itae,
    Iae,
    SsMax,
}

impl ObjectiveArg {
    fn name(self) -> &'static str {
        match self {
            ObjectiveArg::Itae => "itae",
            ObjectiveArg::Iae => "iae",
            ObjectiveArg::SsMax => "ss_max",
        }
    }
}

/// The tune spec: the spec file (if any) with the command line's options over it, parsed and
/// checked by the core so that every error names its field; and the most jobs it can take.
fn tune_spec(
    spec: Option<&std::path::Path>,
    base: Option<&str>,
    objective: Option<ObjectiveArg>,
    budget: Option<f64>,
    evals: Option<u32>,
    seed: Option<u64>,
) -> Result<(tune::TuneSpec, u64), String> {
    use serde_json::{json, Value};
    let mut v = match spec {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            serde_json::from_str::<Value>(&text).map_err(|e| format!("{}: {e}", p.display()))?
        }
        None => json!({}),
    };
    let Some(obj) = v.as_object_mut() else { return Err("the tune spec must be a JSON object".into()) };
    if let Some(b) = base {
        let value = if Scenario::preset(b).is_some() {
            json!(b)
        } else {
            let text =
                std::fs::read_to_string(b).map_err(|e| format!("--base {b}: not a preset, and cannot read it: {e}"))?;
            serde_json::from_str::<Value>(&text).map_err(|e| format!("--base {b}: {e}"))?
        };
        obj.insert("base".into(), value);
    }
    if !obj.contains_key("base") {
        return Err("--base: give a preset name or a scenario file (or \"base\" in --spec)".into());
    }
    if let Some(o) = objective {
        obj.insert("objective".into(), json!(o.name()));
    }
    if let Some(b) = budget {
        obj.insert("budget".into(), serde_json::Number::from_f64(b).map_or(json!(b.to_string()), Value::Number));
    }
    if let Some(n) = evals {
        obj.insert("evaluations".into(), json!(n));
    }
    if let Some(s) = seed {
        obj.insert("seed".into(), json!(s));
    }
    let from = spec.map_or("tune".to_string(), |p| p.display().to_string());
    let spec = tune::spec_from_value(v).map_err(|e| format!("{from}: {e}"))?;
    let tuner = tune::Tuner::new(spec.clone()).map_err(|e| format!("{from}: {e}"))?;
    Ok((spec, tuner.max_jobs()))
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or("expected I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) =
        (i.parse().map_err(|_| "I must be a whole number")?, n.parse().map_err(|_| "N must be a whole number")?);
    if n == 0 || i >= n {
        return Err(format!("need 0 ≤ I < N, got {i}/{n}"));
    }
    Ok((i, n))
}

fn read_sweep(path: &std::path::Path) -> Result<sweep::Sweep, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let spec = sweep::spec_from_json(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    sweep::Sweep::new(spec).map_err(|e| format!("{}: {e}", path.display()))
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
                println!(
                    "{} — {} dt = {} s, T = {} s\n",
                    s.name,
                    s.integrator.method.label(),
                    s.integrator.dt,
                    s.integrator.t_end
                );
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
        Command::Sweep { spec, out, shard, threads, quiet } => {
            let sw = match read_sweep(&spec) {
                Ok(s) => s,
                Err(e) => return bad_input(e),
            };
            if let Some(n) = threads {
                if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n).build_global() {
                    return bad_input(format!("--threads: {e}"));
                }
            }
            let (k, n) = shard.unwrap_or((0, 1));
            let points: Vec<usize> = sw.shard(k, n).collect();
            let bar =
                if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(points.len() as u64) };
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {per_sec}, eta {eta}")
                    .expect("valid template"),
            );
            let t0 = std::time::Instant::now();
            let rows = sweep::run_parallel(&sw, &points, || bar.inc(1));
            bar.finish_and_clear();
            let mut text = sw.csv_header();
            text.push('\n');
            for r in &rows {
                text.push_str(&sw.csv_line(r));
                text.push('\n');
            }
            if let Err(e) = std::fs::write(&out, text) {
                eprintln!("rov-sim: writing {}: {e}", out.display());
                return ExitCode::from(1);
            }
            let secs = t0.elapsed().as_secs_f64();
            eprintln!(
                "rov-sim: {} points × {} loops = {} runs in {secs:.2} s ({:.1} runs/s) → {}",
                points.len(),
                rows.len() / points.len().max(1),
                rows.len(),
                rows.len() as f64 / secs,
                out.display()
            );
            ExitCode::SUCCESS
        }
        Command::Merge { out, spec, shards } => {
            let expected = match spec.as_deref().map(read_sweep) {
                Some(Ok(s)) => Some(s.len()),
                Some(Err(e)) => return bad_input(e),
                None => None,
            };
            let mut texts = Vec::new();
            for p in &shards {
                match std::fs::read_to_string(p) {
                    Ok(t) => texts.push(t),
                    Err(e) => return bad_input(format!("cannot read {}: {e}", p.display())),
                }
            }
            match sweep::merge(&texts, expected) {
                Ok(text) => {
                    if let Err(e) = std::fs::write(&out, text) {
                        eprintln!("rov-sim: writing {}: {e}", out.display());
                        return ExitCode::from(1);
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => bad_input(e),
            }
        }
        Command::Tune { base, out, spec, objective, budget, evals, seed, threads, quiet } => {
            let (spec, total) = match tune_spec(spec.as_deref(), base.as_deref(), objective, budget, evals, seed) {
                Ok(s) => s,
                Err(e) => return bad_input(e),
            };
            if let Some(n) = threads {
                if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n).build_global() {
                    return bad_input(format!("--threads: {e}"));
                }
            }
            let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(total) };
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, eta {eta}")
                    .expect("valid template"),
            );
            let t0 = std::time::Instant::now();
            let result = tune::run_parallel(spec, || bar.inc(1)).and_then(|t| t.files().map(|f| (t, f)));
            bar.finish_and_clear();
            let (tuner, files) = match result {
                Ok(r) => r,
                Err(e) => return bad_input(format!("tune: {e}")),
            };
            let written = rov_sim::output::OutputDir::open(&out).and_then(|mut dir| {
                dir.stage("tuned.json", |w| w.write_all(files.tuned_json.as_bytes()))?;
                dir.stage("tune.json", |w| w.write_all(files.tune_json.as_bytes()))?;
                dir.commit("tune.json")
            });
            match written {
                Ok(paths) => paths.iter().for_each(|p| println!("wrote {}", p.display())),
                Err(e) => {
                    eprintln!("rov-sim: writing {}: {e}", out.display());
                    return ExitCode::from(1);
                }
            }
            let (report, _) = tuner.report().expect("files were made from it");
            print!("{}", report::tune_table(&report));
            eprintln!("rov-sim: tuned {} loops in {:.2} s", report.loops.len(), t0.elapsed().as_secs_f64());
            for n in &report.notes {
                eprintln!("rov-sim: note: {n}");
            }
            if report.loops.iter().any(|l| l.tuned.is_none()) {
                return ExitCode::from(4);
            }
            ExitCode::SUCCESS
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
