//! Monte Carlo studies as sweeps over `seed` (docs/world.md#monte-carlo): the same seed gives
//! the same bytes at any thread count and shard split, and `rov-sim summary` gives the same
//! summary from a merged study as from the unsharded one, with statistics that are those of
//! the rows it summarises.

mod common;
use common::*;
use rov_sim::config::Scenario;
use std::path::{Path, PathBuf};

/// Case 1 with realistic sensors, dispersed model and initial state, 3 s at 2 ms, over 6
/// seeds × 2 noise levels: 12 points of 3 loops.
fn spec(dir: &Path) -> PathBuf {
    let mut base = Scenario::real_case(1);
    base.integrator.dt = 0.002;
    base.integrator.control_period = Some(0.01);
    base.integrator.t_end = 3.0;
    base.dispersion.model.m = [0.1; 3];
    base.dispersion.initial_eta = [0.05, 0.05, 0.02];
    let spec = serde_json::json!({
        "base": base,
        "axes": [{"path": "sensors.nu.sigma[0]", "values": {"list": [1e-4, 1e-2]}},
                 {"path": "seed", "values": {"linspace": {"start": 1, "stop": 6, "num": 6}}}],
        "metrics": ["max_abs_error_ss", "est_max_ss", "tau_dot_rms_ss", "saturated_share"]
    });
    let p = dir.join("mc.json");
    std::fs::write(&p, spec.to_string()).unwrap();
    p
}

fn run(args: &[&str], paths: &[&Path]) {
    let mut c = bin();
    c.args(args);
    for p in paths {
        c.arg(p);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
}

#[test]
fn seeded_studies_repeat_at_any_split_and_summarise_their_rows() {
    let dir = tmpdir("montecarlo");
    let spec = spec(&dir);
    let (one, two) = (dir.join("t1.csv"), dir.join("t2.csv"));
    run(&["sweep", "--quiet", "--threads", "1", "--spec"], &[&spec, Path::new("--out"), &one]);
    run(&["sweep", "--quiet", "--threads", "2", "--spec"], &[&spec, Path::new("--out"), &two]);
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap(), "1 and 2 threads");
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("s{k}.csv"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let split = format!("{k}/3");
        run(&["sweep", "--quiet", "--shard", &split, "--spec"], &[&spec, Path::new("--out"), s]);
    }
    let merged = dir.join("merged.csv");
    let mut args: Vec<&Path> = vec![&spec, Path::new("--out"), &merged];
    args.extend(shards.iter().map(PathBuf::as_path));
    run(&["merge", "--spec"], &args);
    assert_eq!(std::fs::read(&merged).unwrap(), std::fs::read(&one).unwrap(), "3 shards merged");
    let (sum1, sum2) = (dir.join("sum1.csv"), dir.join("sum2.csv"));
    for (rows, out) in [(&one, &sum1), (&merged, &sum2)] {
        run(&["summary", "--band", "0.1", "--spec"], &[&spec, Path::new("--rows"), rows, Path::new("--out"), out]);
    }
    let text = std::fs::read_to_string(&sum1).unwrap();
    assert_eq!(text, std::fs::read_to_string(&sum2).unwrap(), "summaries of the merged and the unsharded study");

    // The summary's figures are the rows' own: recompute the median and the share within the
    // band of one group from the sweep's CSV.
    let csv = std::fs::read_to_string(&one).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let group: Vec<&Vec<&str>> =
        rows.iter().filter(|r| r[col("sensors.nu.sigma[0]")] == "0.01" && r[col("loop")] == "proposed_hgdo").collect();
    assert_eq!(group.len(), 6, "six seeds");
    // Over the runs that finished (a diverged run has no steady-state error).
    let finished: Vec<&&Vec<&str>> = group.iter().filter(|r| r[col("status")] == "finished").collect();
    let mut e: Vec<f64> = finished.iter().map(|r| r[col("max_abs_error_ss_x")].parse().unwrap()).collect();
    e.sort_by(f64::total_cmp);
    let median = rov_sim::sweep::summary::quantile(&e, 0.5).unwrap();
    let within = finished
        .iter()
        .filter(|r| {
            ["x", "y", "psi"].iter().all(|d| r[col(&format!("max_abs_error_ss_{d}"))].parse::<f64>().unwrap() <= 0.1)
        })
        .count() as f64
        / 6.0;
    let diverged = (6 - finished.len()).to_string();
    let sh: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let scol = |name: &str| sh.iter().position(|h| *h == name).unwrap();
    let line: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|l| l[scol("sensors.nu.sigma[0]")] == "0.01" && l[scol("loop")] == "proposed_hgdo")
        .unwrap();
    assert_eq!(line[scol("runs")], "6");
    assert_eq!(line[scol("diverged")], diverged);
    assert_eq!(line[scol("max_abs_error_ss_x_median")].parse::<f64>().unwrap(), median);
    assert_eq!(line[scol("within_band")].parse::<f64>().unwrap(), within);
    assert_eq!(text.lines().count(), 1 + 2 * 3, "a header and one line per noise level and loop");

    // A study cut short is refused, naming what is missing.
    let cut = dir.join("cut.csv");
    let keep: Vec<&str> = csv.lines().take(10).collect();
    std::fs::write(&cut, keep.join("\n") + "\n").unwrap();
    let o = bin()
        .args(["summary", "--spec"])
        .arg(&spec)
        .arg("--rows")
        .arg(&cut)
        .arg("--out")
        .arg(dir.join("x.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("holds 9 rows; the sweep has 36"), "{}", stderr(&o));
}

/// The rows (as CSV lines) and the summary lines over `seed` of a sweep spec, through the library.
fn rows_and_summary(spec: serde_json::Value) -> (Vec<String>, Vec<String>) {
    use rov_sim::sweep::{self, summary};
    let sw = sweep::Sweep::new(sweep::spec_from_value(spec).unwrap()).unwrap();
    let lines: Vec<String> = (0..sw.len()).flat_map(|i| sw.run_point(i)).map(|r| sw.csv_line(&r)).collect();
    let csv = format!("{}\n{}\n", sw.csv_header(), lines.join("\n"));
    let opts = summary::SummaryOptions { over: "seed".into(), band: [0.05; 3] };
    let text = summary::summarize(&sw, csv.as_bytes(), &opts).unwrap();
    (lines, text.lines().map(String::from).collect())
}

/// `line` without its fields `drop` (indices into its comma-separated fields).
fn without(line: &str, drop: &[usize]) -> String {
    let kept: Vec<&str> = line.split(',').enumerate().filter(|(k, _)| !drop.contains(k)).map(|(_, f)| f).collect();
    kept.join(",")
}

/// A two-parameter map with seeds per cell (the page's Monte Carlo map) is a sweep of three
/// axes, `seed` last. Each of its cells is the study of that cell alone: at a = a_j its rows and
/// its summary lines are those of the one-parameter study (σ × seed) on the base with a = a_j,
/// byte for byte once the a column (and the grid index) is set aside; every cell runs the same
/// seeds.
#[test]
fn a_map_with_seeds_per_cell_summarises_each_cell_as_its_own_study() {
    let mut base = Scenario::real_case(1);
    base.integrator.dt = 0.002;
    base.integrator.t_end = 2.0;
    base.dispersion.initial_eta = [0.05, 0.05, 0.02];
    let base = serde_json::to_value(base).unwrap();
    let sigma = serde_json::json!({"path": "sensors.nu.sigma[0]", "values": {"list": [1e-4, 1e-2]}});
    let seed = serde_json::json!({"path": "seed", "values": {"linspace": {"start": 1, "stop": 3, "num": 3}}});
    let scale = serde_json::json!({"path": "disturbance.scale", "values": {"list": [0.5, 2.0]}});
    let (rows, summary) = rows_and_summary(serde_json::json!({"base": base, "axes": [sigma, scale, seed]}));
    assert_eq!(rows.len(), 2 * 2 * 3 * 3, "2 × 2 cells × 3 seeds × 3 loops");
    assert_eq!(summary.len(), 1 + 2 * 2 * 3, "a header and a line per cell and loop");
    assert!(summary[0].starts_with("sensors.nu.sigma[0],disturbance.scale,loop,runs,diverged,within_band,"));
    for a in ["0.5", "2.0"] {
        let mut one = base.clone();
        one["disturbance"]["scale"] = serde_json::json!(a.parse::<f64>().unwrap());
        let (rows1, summary1) = rows_and_summary(serde_json::json!({"base": one, "axes": [sigma, seed]}));
        // Rows: index, σ, a, seed, …; the one-parameter study's: index, σ, seed, ….
        let cell: Vec<String> =
            rows.iter().filter(|l| l.split(',').nth(2) == Some(a)).map(|l| without(l, &[0, 2])).collect();
        assert_eq!(cell, rows1.iter().map(|l| without(l, &[0])).collect::<Vec<_>>(), "rows at a = {a}");
        let lines: Vec<String> =
            summary[1..].iter().filter(|l| l.split(',').nth(1) == Some(a)).map(|l| without(l, &[1])).collect();
        assert_eq!(lines, summary1[1..], "summary at a = {a}");
    }
    // Every cell's runs are seeds 1, 2, 3 in that order (three loops each).
    let seeds: Vec<&str> = rows.iter().map(|l| l.split(',').nth(3).unwrap()).collect();
    assert!(seeds.chunks(9).all(|c| c == ["1.0", "1.0", "1.0", "2.0", "2.0", "2.0", "3.0", "3.0", "3.0"]), "{seeds:?}");
}
