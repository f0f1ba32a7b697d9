//! Parameter sweeps: the paper's claim 5 (robustness) as a map over one or two parameters, and
//! Monte Carlo replications of each map point as a third axis (`seed`).
//!
//! A [`SweepSpec`] is a base scenario, one to three axes — each names a parameter by its config
//! path (`plant.model_error`, `disturbance.scale`, `loops[0].controller.k2`, `loops[*].observer.k1[2]`)
//! with a list, linspace or logspace of values — the loops to run and the metric groups to
//! keep. Each grid point runs metrics-only and records its status. Points are independent and
//! deterministic, so any split of the grid (threads, shards, machines) gives the same rows, bit
//! for bit.
//!
//! A path ending at a list of numbers (a gain vector) sets every element: `loops[0].controller.k2
//! = 4` means `k2 = 4 I`. `[*]` applies to every element of a list (every loop that has the field).
//!
//! Sizes are checked before memory: the grid's size is computed from the axes' lengths in
//! checked `u64` arithmetic (the same on wasm32, where `usize` has 32 bits) and refused above
//! [`MAX_POINTS`] before any value is generated. Validation runs once per axis value, not per
//! grid point (see [`Sweep::with_progress`]). [`run::run_ordered`] streams rows in grid order
//! with bounded memory, [`stream::write_csv`] into a resumable CSV; [`merge::merge`] joins
//! shards strictly.

pub mod merge;
mod rows;
pub mod run;
pub mod shard;
pub mod stream;
pub mod summary;

use crate::config::{self, ConfigError, Scenario};
use crate::config_path::set_path;
use crate::metrics::LoopMetrics;
use crate::sim::exo::ExoTable;
use crate::validate::{validate_with, Checks, COMBINED_CHECKS};
use crate::{SimOptions, Simulation, Status};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::fmt::Write as _;

pub use crate::limits::MAX_POINTS;

/// What to sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
// Results cross to JS as JSON-compatible values: absent is `null`, so type it so.
#[cfg_attr(feature = "wasm", tsify(missing_as_null))]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The scenario every grid point starts from.
    pub base: Scenario,
    /// One to three axes (a map's two parameters, and `seed` for replications of each point);
    /// the first varies slowest.
    pub axes: Vec<Axis>,
    /// Ids of the base's loops to run (default: all).
    #[serde(default)]
    pub loops: Option<Vec<String>>,
    /// Metric groups to keep (default: all of [`METRIC_GROUPS`]; [`WORLD_GROUPS`] by name).
    #[serde(default)]
    pub metrics: Option<Vec<String>>,
}

/// One axis: a config path and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub path: String,
    pub values: AxisValues,
}

/// The values of an axis: `{"list": [...]}`, `{"linspace": {"start", "stop", "num"}}` (evenly
/// spaced, both ends included) or `{"logspace": {...}}` (geometrically spaced between `start`
/// and `stop`, both > 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AxisValues {
    List(Vec<f64>),
    Linspace(Span),
    Logspace(Span),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct Span {
    pub start: f64,
    pub stop: f64,
    /// Number of values, ≥ 1 (1 gives `start`).
    pub num: u32,
}

impl AxisValues {
    /// How many values the axis has, without generating them.
    pub fn count(&self) -> u64 {
        match self {
            AxisValues::List(v) => v.len() as u64,
            AxisValues::Linspace(s) | AxisValues::Logspace(s) => u64::from(s.num),
        }
    }

    /// The values, or a message saying what is wrong. More than [`MAX_POINTS`] is refused
    /// before anything is allocated.
    pub fn values(&self) -> Result<Vec<f64>, String> {
        if self.count() > MAX_POINTS as u64 {
            return Err(format!("has {} values; a sweep has at most {MAX_POINTS} points", self.count()));
        }
        let span = |s: &Span| {
            if !s.start.is_finite() || !s.stop.is_finite() {
                return Err(format!("start and stop must be finite numbers, got {} and {}", s.start, s.stop));
            }
            if s.num == 0 {
                return Err("num must be ≥ 1".into());
            }
            // Before allocating: a grid can never hold more points than this anyway.
            if s.num as usize > MAX_POINTS {
                return Err(format!("num must be at most {MAX_POINTS} (the largest grid), got {}", s.num));
            }
            Ok(())
        };
        let v = match self {
            AxisValues::List(v) => {
                if v.is_empty() {
                    return Err("list must hold at least one value".into());
                }
                if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                    return Err(format!("list values must be finite numbers, got {x}"));
                }
                v.clone()
            }
            AxisValues::Linspace(s) => {
                span(s)?;
                let n = s.num as usize;
                // start + (stop − start)·i/(n−1), with the last value exactly `stop`.
                (0..n)
                    .map(|i| {
                        if i + 1 == n && n > 1 {
                            s.stop
                        } else {
                            s.start + (s.stop - s.start) * (i as f64) / ((n.max(2) - 1) as f64)
                        }
                    })
                    .collect()
            }
            AxisValues::Logspace(s) => {
                span(s)?;
                if s.start <= 0.0 || s.stop <= 0.0 {
                    return Err(format!("logspace needs start > 0 and stop > 0, got {} and {}", s.start, s.stop));
                }
                let n = s.num as usize;
                let (a, b) = (libm::log(s.start), libm::log(s.stop));
                (0..n)
                    .map(|i| match i {
                        0 => s.start,
                        _ if i + 1 == n => s.stop,
                        _ => libm::exp(a + (b - a) * (i as f64) / ((n - 1) as f64)),
                    })
                    .collect()
            }
        };
        Ok(v)
    }
}

/// Metric groups a sweep can keep, each with its columns' suffixes.
pub const METRIC_GROUPS: [(&str, &[&str]); 13] = [
    ("max_abs_error_ss", &["x", "y", "psi"]),
    ("settle_time", &["x", "y", "psi"]),
    ("iae", &["x", "y", "psi"]),
    ("ise", &["x", "y", "psi"]),
    ("itae", &["x", "y", "psi"]),
    ("est_max_ss", &["u", "v", "r"]),
    ("est_rms_ss", &["u", "v", "r"]),
    ("est_settle_time", &["u", "v", "r"]),
    ("control_energy", &[]),
    ("tau_total_variation_ss", &["u", "v", "r"]),
    ("tau_rms_ss", &["u", "v", "r"]),
    ("tau_range_ss", &["u", "v", "r"]),
    ("kappa1", &[]),
];

/// Metric groups a sweep keeps only when named: the actuators' and the wear's
/// (docs/world.md#actuators), left out of the default so that a default sweep's columns stay
/// what they were.
pub const WORLD_GROUPS: [(&str, &[&str]); 3] =
    [("tau_peak", &["u", "v", "r"]), ("tau_dot_rms_ss", &["u", "v", "r"]), ("saturated_share", &["u", "v", "r"])];

fn group_values(group: &str, m: &LoopMetrics) -> Vec<Option<f64>> {
    let three = |v: Option<[f64; 3]>| v.map_or(vec![None; 3], |a| a.iter().map(|x| Some(*x)).collect());
    let opt3 = |v: [Option<f64>; 3]| v.to_vec();
    let est = m.estimation.as_ref();
    match group {
        "max_abs_error_ss" => three(m.max_abs_error_ss),
        "settle_time" => opt3(m.settle_time),
        "iae" => three(Some(m.iae)),
        "ise" => three(Some(m.ise)),
        "itae" => three(Some(m.itae)),
        "est_max_ss" => three(est.and_then(|e| e.max_ss)),
        "est_rms_ss" => three(est.and_then(|e| e.rms_ss)),
        "est_settle_time" => est.map_or(vec![None; 3], |e| opt3(e.settle_time)),
        "control_energy" => vec![Some(m.control_energy)],
        "tau_total_variation_ss" => three(m.tau_total_variation_ss),
        "tau_rms_ss" => three(m.tau_rms_ss),
        "tau_range_ss" => three(m.tau_range_ss),
        "kappa1" => vec![m.stability.as_ref().map(|s| s.kappa1)],
        "tau_peak" => three(Some(m.tau_peak)),
        "tau_dot_rms_ss" => three(m.tau_dot_rms_ss),
        "saturated_share" => three(m.saturated_share),
        _ => unreachable!("groups are checked in Sweep::new"),
    }
}

/// One result row: a loop at a grid point.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
// Results cross to JS as JSON-compatible values: absent is `null`, so type it so.
#[cfg_attr(feature = "wasm", tsify(missing_as_null))]
pub struct SweepRow {
    /// Grid point index (row-major: the first axis varies slowest).
    pub index: usize,
    /// The axis values at this point.
    pub values: Vec<f64>,
    pub loop_id: String,
    pub status: Status,
    /// Values of [`Sweep::metric_columns`], null where a metric does not exist (e.g. a
    /// diverged run never reached the steady-state window).
    pub metrics: Vec<Option<f64>>,
}

/// One grid point's rows and the same rows as CSV lines, for callers that collect both.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
pub struct PointResult {
    pub rows: Vec<SweepRow>,
    pub csv: String,
}

/// A validated sweep, ready to run point by point.
#[derive(Clone, Debug)]
pub struct Sweep {
    spec: SweepSpec,
    base: Value,
    axes: Vec<Vec<f64>>,
    groups: Vec<&'static str>,
    columns: Vec<String>,
    /// The reference and disturbance of the first point run, shared by every point they fit.
    exo: std::sync::OnceLock<Option<std::sync::Arc<ExoTable>>>,
    /// The selected loops' ids, in the base's order: the rows of every point.
    loop_ids: Vec<String>,
}

fn err(path: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError { path: path.into(), message: message.into() }
}

/// The grid's size and each axis's values: one to three axes, at most [`MAX_POINTS`] points
/// (counted before any value is generated).
fn grid(spec: &SweepSpec) -> Result<(usize, Vec<Vec<f64>>), ConfigError> {
    if spec.axes.is_empty() || spec.axes.len() > 3 {
        return Err(err("axes", format!("must list one to three axes, got {}", spec.axes.len())));
    }
    let mut points: u64 = 1;
    for (k, a) in spec.axes.iter().enumerate() {
        if a.values.count() == 0 {
            a.values.values().map_err(|m| err(format!("axes[{k}].values"), m))?;
        }
        points = points.saturating_mul(a.values.count());
    }
    if points > MAX_POINTS as u64 {
        let counts: Vec<String> = spec.axes.iter().map(|a| a.values.count().to_string()).collect();
        let size = match (counts.len(), spec.axes.iter().map(|a| a.values.count()).try_fold(1u64, u64::checked_mul)) {
            (1, _) => counts[0].clone(),
            (_, Some(p)) => format!("{} = {p}", counts.join(" × ")),
            (_, None) => format!("{} (more than 2⁶⁴)", counts.join(" × ")),
        };
        return Err(err("axes", format!("the grid has {size} points; at most {MAX_POINTS} are allowed")));
    }
    let mut axes = Vec::new();
    for (k, a) in spec.axes.iter().enumerate() {
        axes.push(a.values.values().map_err(|m| err(format!("axes[{k}].values"), m))?);
    }
    Ok((points as usize, axes))
}

/// The ids of the loops the sweep runs, in the base's order: those `loops` names (each must be
/// in the base), or all.
fn selected_loops(spec: &SweepSpec) -> Result<Vec<String>, ConfigError> {
    let ids: Vec<&str> = spec.base.loops.iter().map(|l| l.id.as_str()).collect();
    if let Some(sel) = &spec.loops {
        if sel.is_empty() {
            return Err(err("loops", "must name at least one loop (or be omitted for all)"));
        }
        for (i, id) in sel.iter().enumerate() {
            if !ids.contains(&id.as_str()) {
                return Err(err(format!("loops[{i}]"), format!("no loop {id:?} in base; it has {}", ids.join(", "))));
            }
        }
    }
    Ok(ids
        .iter()
        .filter(|id| spec.loops.as_ref().is_none_or(|sel| sel.iter().any(|s| s == *id)))
        .map(|s| s.to_string())
        .collect())
}

/// The metric groups the rows keep: those `metrics` names, or the paper's ([`METRIC_GROUPS`]).
fn metric_groups(spec: &SweepSpec) -> Result<Vec<&'static str>, ConfigError> {
    let Some(sel) = &spec.metrics else {
        return Ok(METRIC_GROUPS.iter().map(|g| g.0).collect());
    };
    let all: Vec<&'static str> = METRIC_GROUPS.iter().chain(&WORLD_GROUPS).map(|g| g.0).collect();
    let mut groups = Vec::new();
    for (i, name) in sel.iter().enumerate() {
        match all.iter().find(|a| **a == name.as_str()) {
            Some(a) => groups.push(*a),
            None => {
                return Err(err(
                    format!("metrics[{i}]"),
                    format!("unknown metric {name:?}; choose from {}", all.join(", ")),
                ))
            }
        }
    }
    Ok(groups)
}

impl Sweep {
    /// Checks the spec and that every grid point's scenario is valid; errors name the field.
    pub fn new(spec: SweepSpec) -> Result<Self, ConfigError> {
        Self::with_progress(spec, |_, _| {})
    }

    /// As [`Sweep::new`], calling `progress(done, total)` after each scenario validated (for a
    /// progress bar: a 1000 × 1000 grid takes 2000 validations).
    ///
    /// Each axis value is validated once, with the other axes at their first values: every
    /// field's check depends on that field alone except those under
    /// [`COMBINED_CHECKS`], so when at most one axis touches
    /// those, a point is valid exactly when each of its axis values is. When two axes touch
    /// them (e.g. `dt` against `t_end`), each axis value's fields are still checked once and
    /// each point only the integrator's combined checks (see `validate_combined`). Points run metrics-only, so
    /// the recorder's memory limit does not apply.
    pub fn with_progress(spec: SweepSpec, mut progress: impl FnMut(usize, usize)) -> Result<Self, ConfigError> {
        let (points, axes) = grid(&spec)?;
        let loop_ids = selected_loops(&spec)?;
        let groups = metric_groups(&spec)?;
        let columns = METRIC_GROUPS
            .iter()
            .chain(&WORLD_GROUPS)
            .filter(|(g, _)| groups.contains(g))
            .flat_map(|(g, sfx)| {
                if sfx.is_empty() {
                    vec![g.to_string()]
                } else {
                    sfx.iter().map(|s| format!("{g}_{s}")).collect()
                }
            })
            .collect();
        let base = spec.base.to_full_value();
        let sweep = Self { spec, base, axes, groups, columns, loop_ids, exo: Default::default() };
        sweep.validate_grid(points, &mut progress)?;
        Ok(sweep)
    }

    /// The points to validate so that every point is known valid (see [`Sweep::with_progress`]).
    fn validate_grid(&self, points: usize, progress: &mut dyn FnMut(usize, usize)) -> Result<(), ConfigError> {
        let combined = |a: &Axis| COMBINED_CHECKS.iter().any(|p| a.path.starts_with(p));
        let lens: Vec<usize> = self.axes.iter().map(Vec::len).collect();
        if self.spec.axes.iter().filter(|a| combined(a)).count() > 1 {
            return self.validate_combined(points, &lens, progress);
        }
        let total = lens.iter().sum();
        let mut done = 0;
        // Row-major: axis k's value j with every other axis at its first value.
        for k in 0..lens.len() {
            let stride: usize = lens[k + 1..].iter().product();
            for j in 0..lens[k] {
                self.scenario(j * stride)?;
                done += 1;
                progress(done, total);
            }
        }
        Ok(())
    }

    /// Two or more axes touch fields whose checks combine ([`COMBINED_CHECKS`]; for a sweep, which
    /// records nothing, only the integrator's): each axis value's fields are checked once (the
    /// other axes at their first values, combined checks off), and every point only the integrator's
    /// combined checks, on the integrator section alone (microseconds, where a whole scenario
    /// takes ~0.1 ms: 10⁶ points in seconds, not minutes). The first point, in grid order, that
    /// either pass refuses is then validated whole, so the error is the one per-point validation
    /// gives; `tests/fuzz_sweep.rs` checks that the decisions agree.
    fn validate_combined(
        &self,
        points: usize,
        lens: &[usize],
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(), ConfigError> {
        let fields = Checks { record: false, warnings: false, combined: false, holding: false };
        let total = lens.iter().sum::<usize>() + points;
        let mut done = 0;
        let mut field_ok: Vec<Vec<bool>> = Vec::with_capacity(lens.len());
        for k in 0..lens.len() {
            let stride: usize = lens[k + 1..].iter().product();
            let mut ok = Vec::with_capacity(lens[k]);
            for j in 0..lens[k] {
                ok.push(self.scenario_with(j * stride, fields).is_ok());
                done += 1;
                progress(done, total);
            }
            field_ok.push(ok);
        }
        let base = self.base.get("integrator").cloned().unwrap_or(Value::Null);
        let integrator_ok = |values: &[f64]| {
            let mut j = base.clone();
            for (a, x) in self.spec.axes.iter().zip(values) {
                if let Some(rel) = a.path.strip_prefix("integrator.") {
                    if set_path(&mut j, rel, *x).is_err() {
                        return false;
                    }
                }
            }
            // Through the path-tracking deserialiser `config::from_value` uses (same outcome):
            // the module then holds one copy of IntegratorConfig's code.
            serde_path_to_error::deserialize::<_, config::IntegratorConfig>(&j)
                .is_ok_and(|ig| crate::validate::integrator_combined_errors(&ig).is_empty())
        };
        // Row-major: axis k's value at point i is i / strides[k] % lens[k].
        let strides: Vec<usize> = (0..lens.len()).map(|k| lens[k + 1..].iter().product()).collect();
        for i in 0..points {
            let fields = (0..lens.len()).all(|k| field_ok[k][i / strides[k] % lens[k]]);
            let ok = fields && integrator_ok(&self.point(i));
            if !ok {
                // Whole, for the message; should the two passes be stricter than it, go on.
                self.scenario(i)?;
            }
            done += 1;
            if done % 1024 == 0 || done == total {
                progress(done, total);
            }
        }
        Ok(())
    }

    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// Number of grid points (at most [`MAX_POINTS`]).
    pub fn len(&self) -> usize {
        self.axes.iter().map(Vec::len).product()
    }

    /// The ids of the loops every point runs, in row order.
    pub fn loop_ids(&self) -> &[String] {
        &self.loop_ids
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn axis_values(&self) -> &[Vec<f64>] {
        &self.axes
    }

    /// The metric columns of every row, e.g. `max_abs_error_ss_x`.
    pub fn metric_columns(&self) -> &[String] {
        &self.columns
    }

    /// Axis values at point `i`.
    pub fn point(&self, i: usize) -> Vec<f64> {
        let mut rest = i;
        let mut v = vec![0.0; self.axes.len()];
        for k in (0..self.axes.len()).rev() {
            let n = self.axes[k].len();
            v[k] = self.axes[k][rest % n];
            rest /= n;
        }
        v
    }

    /// The scenario at point `i` (only the selected loops), validated for a metrics-only run.
    pub fn scenario(&self, i: usize) -> Result<Scenario, ConfigError> {
        self.scenario_with(i, Checks { record: false, warnings: false, combined: true, holding: false })
    }

    fn scenario_with(&self, i: usize, checks: Checks) -> Result<Scenario, ConfigError> {
        if i >= self.len() {
            return Err(err("", format!("point index {i} out of range: the grid has {} points", self.len())));
        }
        let values = self.point(i);
        let mut j = self.base.clone();
        for (k, (a, x)) in self.spec.axes.iter().zip(&values).enumerate() {
            set_path(&mut j, &a.path, *x).map_err(|m| err(format!("axes[{k}].path"), format!("{:?}: {m}", a.path)))?;
        }
        let mut s = config::from_value(&j)
            .map_err(|e| err(e.path, format!("{} (sweep point {i}: {})", e.message, self.describe(&values))))?;
        if let Some(sel) = &self.spec.loops {
            s.loops.retain(|l| sel.contains(&l.id));
        }
        let report = validate_with(&s, checks);
        if let Some(e) = report.errors.into_iter().next() {
            return Err(err(e.path, format!("{} (sweep point {i}: {})", e.message, self.describe(&values))));
        }
        Ok(s)
    }

    fn describe(&self, values: &[f64]) -> String {
        self.spec.axes.iter().zip(values).map(|(a, v)| format!("{} = {v}", a.path)).collect::<Vec<_>>().join(", ")
    }

    /// Runs point `i`: one row per selected loop, in the base's loop order.
    ///
    /// # Panics
    /// If `i` is out of range ([`Sweep::try_run_point`] returns an error instead); every point
    /// in range was validated by [`Sweep::new`].
    pub fn run_point(&self, i: usize) -> Vec<SweepRow> {
        self.try_run_point(i).unwrap_or_else(|e| panic!("sweep point {i}: {e}"))
    }

    /// Runs point `i`, or says why it cannot (out of range).
    pub fn try_run_point(&self, i: usize) -> Result<Vec<SweepRow>, ConfigError> {
        let s = self.scenario(i)?;
        let exo = self.exo.get_or_init(|| ExoTable::new(&s).map(std::sync::Arc::new)).clone();
        let mut sim = Simulation::with_exo(s, SimOptions { record: false, check_holding: false }, exo)?;
        sim.run();
        let values = self.point(i);
        let rows = sim
            .metrics()
            .into_iter()
            .map(|m| SweepRow {
                index: i,
                values: values.clone(),
                loop_id: m.id.clone(),
                status: m.status.clone(),
                metrics: self.row_metrics(&m),
            })
            .collect();
        Ok(rows)
    }

    /// A loop's metrics as the values of [`Sweep::metric_columns`].
    pub fn row_metrics(&self, m: &LoopMetrics) -> Vec<Option<f64>> {
        self.groups.iter().flat_map(|g| group_values(g, m)).collect()
    }

    /// The CSV header: `index`, the axis paths, `loop`, `status`, `diverged_at`, the metrics.
    pub fn csv_header(&self) -> String {
        let mut cols = vec!["index".to_string()];
        cols.extend(self.spec.axes.iter().map(|a| a.path.clone()));
        cols.extend(["loop".into(), "status".into(), "diverged_at".into()]);
        cols.extend(self.columns.iter().cloned());
        cols.join(",")
    }

    /// One CSV line (no newline): numbers in shortest round-trip form, empty where null.
    pub fn csv_line(&self, r: &SweepRow) -> String {
        let mut buf = ryu::Buffer::new();
        let mut line = String::new();
        let _ = write!(line, "{}", r.index);
        for v in &r.values {
            line.push(',');
            line.push_str(buf.format(*v));
        }
        let (status, at) = match &r.status {
            Status::Running => ("running", None),
            Status::Finished => ("finished", None),
            Status::Diverged { t, .. } => ("diverged", Some(*t)),
        };
        let _ = write!(line, ",{},{status},", r.loop_id);
        if let Some(t) = at {
            line.push_str(buf.format(t));
        }
        for m in &r.metrics {
            line.push(',');
            if let Some(x) = m {
                line.push_str(buf.format(*x));
            }
        }
        line
    }

    /// The points of shard `k` of `n` (round-robin, so slow and fast regions of the grid
    /// spread evenly over the shards).
    pub fn shard(&self, k: usize, n: usize) -> impl Iterator<Item = usize> {
        (k..self.len()).step_by(n.max(1))
    }

    /// How many points shard `k` of `n` has.
    pub fn shard_len(&self, k: usize, n: usize) -> usize {
        let n = n.max(1);
        if k >= self.len() {
            0
        } else {
            (self.len() - k).div_ceil(n)
        }
    }
}

/// Parses a sweep spec from JSON text. `base` may be a preset name (`"case1"`) instead of a
/// scenario. Errors name the field path, as for a scenario.
///
/// A leading byte-order mark is accepted; nesting and list lengths are checked on the text
/// before it is parsed ([`crate::input::check_shape`]).
pub fn spec_from_json(text: &str) -> Result<SweepSpec, ConfigError> {
    let text = crate::input::strip_bom(text);
    crate::input::check_shape(text, crate::input::Doc::SweepSpec)?;
    let v: Value = serde_json::from_str(text).map_err(|e| err("", e.to_string()))?;
    spec_from_value(v)
}

pub fn spec_from_value(mut v: Value) -> Result<SweepSpec, ConfigError> {
    if let Some(name) = v.get("base").and_then(Value::as_str).map(str::to_string) {
        let s = Scenario::preset(&name).ok_or_else(|| {
            err("base", format!("unknown preset {name:?}; choose one of {}", Scenario::PRESETS.join(", ")))
        })?;
        v["base"] = serde_json::to_value(s).expect("presets serialise");
    }
    serde_path_to_error::deserialize(&v).map_err(|e| {
        let path = e.path().to_string();
        config::refine(&v, &path).unwrap_or_else(|| err(config::clean_path(&path), e.inner().to_string()))
    })
}

/// Runs `points` on every core (rayon), calling `progress` once per finished point; the rows
/// come back in the order of `points`.
#[cfg(feature = "parallel")]
pub fn run_parallel(sweep: &Sweep, points: &[usize], progress: impl Fn() + Sync) -> Vec<SweepRow> {
    use rayon::prelude::*;
    points
        .par_iter()
        .map(|&i| {
            let rows = sweep.run_point(i);
            progress();
            rows
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(axes: Vec<Axis>) -> SweepSpec {
        let mut base = Scenario::paper_case(1);
        base.integrator.t_end = 1.0;
        SweepSpec { base, axes, loops: None, metrics: None }
    }

    fn axis(path: &str, v: Vec<f64>) -> Axis {
        Axis { path: path.into(), values: AxisValues::List(v) }
    }

    #[test]
    fn spacing() {
        let lin = AxisValues::Linspace(Span { start: 0.0, stop: 1.0, num: 21 }).values().unwrap();
        assert_eq!(lin.len(), 21);
        assert_eq!((lin[0], lin[10], lin[20]), (0.0, 0.5, 1.0));
        let log = AxisValues::Logspace(Span { start: 1e-3, stop: 1e-1, num: 3 }).values().unwrap();
        assert_eq!(log[0], 1e-3);
        assert!((log[1] - 1e-2).abs() < 1e-17);
        assert_eq!(log[2], 1e-1);
        assert_eq!(AxisValues::Linspace(Span { start: 2.0, stop: 3.0, num: 1 }).values().unwrap(), vec![2.0]);
        assert!(AxisValues::Logspace(Span { start: 0.0, stop: 1.0, num: 3 })
            .values()
            .unwrap_err()
            .contains("start > 0"));
    }

    #[test]
    fn paths_set_numbers_and_gain_vectors() {
        let sw = Sweep::new(spec(vec![
            axis("loops[*].controller.k2", vec![4.0]),
            axis("plant.model_error", vec![0.2, 0.3]),
        ]))
        .unwrap();
        assert_eq!(sw.len(), 2);
        assert_eq!(sw.point(1), vec![4.0, 0.3]);
        let s = sw.scenario(1).unwrap();
        assert_eq!(s.plant.model_error, 0.3);
        for l in &s.loops {
            let k2 = match &l.controller {
                crate::control::ControllerConfig::Proposed(g) => g.k2,
                crate::control::ControllerConfig::Traditional(g) => g.k2,
            };
            assert_eq!(k2, [4.0; 3], "{}", l.id);
        }
        let sw = Sweep::new(spec(vec![axis("loops[0].observer.k1[2]", vec![7.0])])).unwrap();
        match &sw.scenario(0).unwrap().loops[0].observer {
            crate::observer::ObserverConfig::Ftdo(g) => assert_eq!(g.k1, [20.0, 20.0, 7.0]),
            o => panic!("{o:?}"),
        }
    }

    #[test]
    fn bad_paths_and_values_are_named() {
        let e = Sweep::new(spec(vec![axis("plant.mass", vec![1.0])])).unwrap_err();
        assert_eq!(e.path, "axes[0].path");
        assert_eq!(e.message, "\"plant.mass\": no field \"mass\" here; fields: model_error, nominal");
        let e = Sweep::new(spec(vec![axis("loops[7].controller.k2", vec![1.0])])).unwrap_err();
        assert_eq!(e.message, "\"loops[7].controller.k2\": loops[7] is out of range: it has 3 elements");
        let e = Sweep::new(spec(vec![axis("plant", vec![1.0])])).unwrap_err();
        assert!(e.message.contains("is not a number or a list of numbers"), "{e}");
        let e = Sweep::new(spec(vec![axis("loops[0].observer.beta1", vec![0.7, 1.2])])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "loops[0].observer.beta1: must be in (0.5, 1), got 1.2 (sweep point 1: loops[0].observer.beta1 = 1.2)"
        );
        let mut sp = spec(vec![axis("plant.model_error", vec![0.1])]);
        sp.loops = Some(vec!["nope".into()]);
        assert_eq!(
            Sweep::new(sp).unwrap_err().to_string(),
            "loops[0]: no loop \"nope\" in base; it has proposed_ftdo, proposed_hgdo, traditional_bsmc"
        );
        let mut sp = spec(vec![axis("plant.model_error", vec![0.1])]);
        sp.metrics = Some(vec!["speed".into()]);
        assert!(Sweep::new(sp).unwrap_err().to_string().starts_with("metrics[0]: unknown metric \"speed\""));
        assert_eq!(Sweep::new(spec(vec![])).unwrap_err().to_string(), "axes: must list one to three axes, got 0");
    }
}
