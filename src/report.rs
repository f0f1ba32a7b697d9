//! Plain-text and file output of runs and claims, shared by the CLI and the tests.

use crate::claims::ClaimsReport;
use crate::metrics::LoopMetrics;
use crate::sim::simulation::{Simulation, Status};
use crate::DOF;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

fn num(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e-2 && x.abs() < 1e4 => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
    }
}

fn status_text(s: &Status) -> String {
    match s {
        Status::Running => "running".into(),
        Status::Finished => "finished".into(),
        Status::Diverged { t, cause } => format!("diverged at t = {t} s: {cause}"),
    }
}

/// The metrics of several loops as an aligned text table, one column per loop.
pub fn metrics_table(loops: &[LoopMetrics]) -> String {
    let mut rows: Vec<(String, String, Vec<String>)> = Vec::new();
    let mut row = |label: String, unit: &str, f: &dyn Fn(&LoopMetrics) -> String| {
        rows.push((label, unit.to_string(), loops.iter().map(f).collect()));
    };
    let pose = ["x", "y", "ψ"];
    let track_unit = ["m", "m", "rad"];
    let est_unit = ["N", "N", "N·m"];
    let w = loops.first().map(|m| m.window).unwrap_or([0.0, 0.0]);
    row("observer".into(), "", &|m| m.observer.clone());
    row("controller".into(), "", &|m| m.controller.clone());
    row("compensation (SPEC 7.4)".into(), "", &|m| {
        m.compensation.map_or("—".into(), |c| format!("{c:?}").to_lowercase())
    });
    for i in 0..3 {
        row(format!("max |e_{}|, t ≥ {} s", pose[i], w[0]), track_unit[i], &|m| {
            num(m.max_abs_error_ss.map(|e| e[i]))
        });
    }
    for i in 0..3 {
        row(format!("settle e_{} (band)", pose[i]), "s", &|m| num(m.settle_time[i]));
    }
    for i in 0..3 {
        row(format!("IAE e_{}", pose[i]), &format!("{}·s", track_unit[i]), &|m| num(Some(m.iae[i])));
    }
    for i in 0..3 {
        row(format!("ITAE e_{}", pose[i]), &format!("{}·s²", track_unit[i]), &|m| num(Some(m.itae[i])));
    }
    for i in 0..3 {
        row(format!("max |τ_d − τ̂_d| {}, ss", DOF[i]), est_unit[i], &|m| {
            num(m.estimation.as_ref().and_then(|e| e.max_ss).map(|e| e[i]))
        });
    }
    for i in 0..3 {
        row(format!("RMS |τ_d − τ̂_d| {}, ss", DOF[i]), est_unit[i], &|m| {
            num(m.estimation.as_ref().and_then(|e| e.rms_ss).map(|e| e[i]))
        });
    }
    for i in 0..3 {
        row(format!("estimate settle {}", DOF[i]), "s", &|m| num(m.estimation.as_ref().and_then(|e| e.settle_time[i])));
    }
    row("∫‖τ‖² dt".into(), "N²·s", &|m| num(Some(m.control_energy)));
    for i in 0..3 {
        row(format!("total variation τ_{}, ss", ["u", "v", "r"][i]), est_unit[i], &|m| {
            num(m.tau_total_variation_ss.map(|e| e[i]))
        });
    }
    for i in 0..3 {
        row(format!("peak |τ_{}|, whole run", ["u", "v", "r"][i]), est_unit[i], &|m| num(Some(m.tau_peak[i])));
    }
    row("eq 26 κ1 (> 0 holds)".into(), "1/s", &|m| num(m.stability.as_ref().map(|s| s.kappa1)));
    row("status".into(), "", &|m| status_text(&m.status));

    let mut widths = vec![rows.iter().map(|r| r.0.chars().count()).max().unwrap_or(0), 6];
    for (j, m) in loops.iter().enumerate() {
        widths.push(rows.iter().map(|r| r.2[j].chars().count()).max().unwrap_or(0).max(m.id.len()));
    }
    let pad = |s: &str, w: usize| format!("{s}{}", " ".repeat(w.saturating_sub(s.chars().count())));
    let mut out = String::new();
    let _ = write!(out, "{}  {}", pad("metric", widths[0]), pad("unit", widths[1]));
    for (j, m) in loops.iter().enumerate() {
        let _ = write!(out, "  {}", pad(&m.id, widths[j + 2]));
    }
    out.push('\n');
    for (label, unit, vals) in &rows {
        let _ = write!(out, "{}  {}", pad(label, widths[0]), pad(unit, widths[1]));
        for (j, v) in vals.iter().enumerate() {
            let _ = write!(out, "  {}", pad(v, widths[j + 2]));
        }
        out.push('\n');
    }
    out
}

/// The claims check as text: each claim, its checks, criteria and figures.
pub fn claims_text(r: &ClaimsReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Claims of the paper (SPEC 6): claims 1–4 on case {}, claim 5 compares case 2 with case 1; compensation reading: {:?}",
        r.case, r.compensation
    );
    for c in &r.claims {
        let _ = writeln!(out, "\nclaim {} {}: {}", c.number, if c.pass { "HOLDS" } else { "FAILS" }, c.statement);
        for k in &c.checks {
            let mark = match k.pass {
                Some(true) => "pass",
                Some(false) => "FAIL",
                None if k.informational => "info",
                None => "n/a ",
            };
            let _ = writeln!(out, "  [{mark}] {} — {}", k.description, k.criterion);
            let figs: Vec<String> = k
                .figures
                .iter()
                .map(|f| {
                    format!(
                        "{} = {}{}",
                        f.label,
                        num(f.value),
                        if f.unit.is_empty() { String::new() } else { format!(" {}", f.unit) }
                    )
                })
                .collect();
            for chunk in figs.chunks(2) {
                let _ = writeln!(out, "         {}", chunk.join("; "));
            }
        }
    }
    out
}

/// What `metrics.json` holds.
#[derive(Serialize)]
pub struct RunSummary<'a> {
    pub scenario: &'a crate::Scenario,
    pub status: Status,
    pub warnings: Vec<String>,
    pub loops: Vec<LoopMetrics>,
}

/// Writes `dir/<loop-id>.csv` for each loop and `dir/metrics.json` (last, as the completion
/// marker), each atomically (see [`crate::output`]).
pub fn write_outputs(sim: &Simulation, dir: &Path) -> Result<Vec<std::path::PathBuf>, crate::output::OutputError> {
    let mut out = crate::output::OutputDir::open(dir)?;
    for l in sim.loops() {
        if let Some(rec) = l.recorder() {
            out.stage(&format!("{}.csv", l.id()), |w| rec.write_csv(w))?;
        }
    }
    let summary = RunSummary {
        scenario: sim.scenario(),
        status: sim.status(),
        warnings: sim.warnings().iter().map(|w| w.to_string()).collect(),
        loops: sim.metrics(),
    };
    let json = serde_json::to_string_pretty(&summary).expect("metrics serialise");
    out.stage("metrics.json", |w| w.write_all(json.as_bytes()))?;
    out.commit("metrics.json")
}
