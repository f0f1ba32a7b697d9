//! The `rov-sim` binary: presets, runs to CSV and JSON, exit codes.

use rov_sim::config::{self, Scenario};
use rov_sim::Simulation;

mod common;
use common::tmpdir;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rov-sim"))
}

#[test]
fn preset_prints_the_preset() {
    for name in Scenario::PRESETS {
        let out = bin().args(["preset", name]).output().unwrap();
        assert!(out.status.success());
        let s = config::from_json(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
        assert_eq!(s, Scenario::preset(name).unwrap());
    }
    let out = bin().args(["preset", "case3"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown preset \"case3\"; choose one of case1, case2"));
}

#[test]
fn run_writes_csv_that_reads_back_to_the_same_bits() {
    let dir = tmpdir("cli-run");
    let mut s = Scenario::paper_case(1);
    s.integrator.t_end = 2.0;
    let cfg = dir.join("s.json");
    std::fs::write(&cfg, s.to_json()).unwrap();
    let out = bin()
        .args(["run", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.join("out"))
        .args(["--every", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    s.recorder.every = 1;
    let mut sim = Simulation::new(s).unwrap();
    sim.run();
    for l in sim.loops() {
        let text = std::fs::read_to_string(dir.join("out").join(format!("{}.csv", l.id()))).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rec = l.recorder().unwrap();
        assert_eq!(header, rec.names());
        let mut expected_prefix = vec![
            "t", "x", "y", "psi", "u", "v", "r", "x_d", "y_d", "psi_d", "e_x", "e_y", "e_psi", "tau_u", "tau_v",
            "tau_r", "taud_u", "taud_v", "taud_r",
        ];
        if l.id() != "traditional_bsmc" {
            expected_prefix.extend(["taudhat_u", "taudhat_v", "taudhat_r"]);
        }
        assert_eq!(&header[..expected_prefix.len()], &expected_prefix[..]);
        let rows: Vec<Vec<f64>> = lines.map(|r| r.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        assert_eq!(rows.len(), 2001, "--every 1 keeps every step");
        for (c, (_, col)) in rec.channels().enumerate() {
            for (r, v) in col.iter().enumerate() {
                assert_eq!(rows[r][c].to_bits(), v.to_bits(), "{} row {r} col {}", l.id(), header[c]);
            }
        }
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/metrics.json")).unwrap()).unwrap();
    assert_eq!(m["loops"].as_array().unwrap().len(), 3);
    assert_eq!(m["status"]["state"], "finished");
    let native = serde_json::to_value(sim.metrics()).unwrap();
    assert_eq!(m["loops"], native);
}

#[test]
fn bad_input_exits_2_with_the_field() {
    let dir = tmpdir("cli-bad");
    let cfg = dir.join("bad.json");
    let text = Scenario::paper_case(1).to_json().replace("\"beta1\": 0.7", "\"beta1\": 1.7");
    std::fs::write(&cfg, text).unwrap();
    let out = bin().args(["run", "--config"]).arg(&cfg).args(["--out"]).arg(dir.join("o")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("loops[0].observer.beta1: must be in (0.5, 1), got 1.7"), "{err}");
    assert!(!dir.join("o").exists(), "nothing is written for a bad config");

    std::fs::write(&cfg, "{ not json").unwrap();
    let out = bin().args(["run", "--config"]).arg(&cfg).args(["--out"]).arg(dir.join("o")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 1 column 3"));

    let out = bin().args(["compare", "--case", "3"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["run", "--config", "/nonexistent.json", "--out", "/tmp/x"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn diverged_run_exits_3_and_keeps_results() {
    let dir = tmpdir("cli-div");
    let mut s = Scenario::paper_case(1);
    s.loops.truncate(2);
    s.integrator.dt = 0.01;
    s.integrator.t_end = 5.0;
    let cfg = dir.join("s.json");
    std::fs::write(&cfg, s.to_json()).unwrap();
    let out = bin().args(["run", "--config"]).arg(&cfg).arg("--out").arg(dir.join("o")).output().unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("warning: integrator.dt: dt = 0.01 s exceeds the RK4 stability estimate"), "{err}");
    assert!(err.contains("diverged at t = "), "{err}");
    assert!(dir.join("o/proposed_hgdo.csv").exists());
}

#[test]
fn compare_prints_tables_and_claims() {
    let out = bin().args(["compare", "--case", "1"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "proposed_ftdo",
        "proposed_hgdo",
        "traditional_bsmc",
        "max |e_x|",
        "claim 1 ",
        "claim 5 ",
        "compensation reading: Literal",
    ] {
        assert!(text.contains(needle), "missing {needle}");
    }
    let out = bin().args(["compare", "--case", "2", "--json", "--compensation", "active"]).output().unwrap();
    assert!(out.status.success());
    let r: rov_sim::claims::ClaimsReport = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r.case, 2);
    assert_eq!(r.claims.len(), 5);
    assert_eq!(r.compensation, rov_sim::control::Compensation::Active);
    assert!(r
        .case2
        .iter()
        .all(|m| m.compensation.is_none() || m.compensation == Some(rov_sim::control::Compensation::Active)));
}

#[test]
fn help_everywhere() {
    for args in [vec!["--help"], vec!["compare", "--help"], vec!["run", "--help"], vec!["preset", "--help"]] {
        let out = bin().args(&args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
}
