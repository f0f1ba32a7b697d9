//! Property/fuzz suite: sweep specs (issue 11). Specs from paths that exist and paths that do
//! not, lists, linspaces and logspaces of any size (`num` up to 2³² − 1), loop and metric
//! selections, a preset or an edited scenario as base, and edited text go through
//! `spec_from_json` and `Sweep::new`. Nothing may panic, hang or abort, nothing is allocated
//! for a grid above the limit, and on small grids validating each axis value once decides
//! exactly what validating every point would (the oracle: a one-point spec per grid point).
//! `PROPTEST_CASES` sets the count (10⁴ by default).

#[path = "common/fuzz.rs"]
mod fuzz;
use fuzz::*;
use proptest::prelude::*;
use rov_sim::sweep::{self, AxisValues, Sweep, MAX_POINTS};
use serde_json::{json, Value};
use std::sync::atomic::{AtomicU64, Ordering};

const PATHS: [&str; 24] = [
    "plant.model_error",
    "disturbance.scale",
    "loops[0].observer.beta1",
    "loops[0].observer.beta2",
    "loops[*].controller.k2",
    "loops[1].observer.k[2]",
    "loops[*].controller.lambda",
    "loops[2].controller.k5",
    "integrator.dt",
    "integrator.t_end",
    "integrator.control_period",
    "recorder.every",
    "metrics.steady_window",
    "divergence_bound",
    "initial.eta[0]",
    "reference.radius",
    "plant.nominal.m[1]",
    "plant",
    "loops[9].observer.k1",
    "loops[x].a",
    "",
    "a..b",
    "plant.model_error.x",
    "loops[*]",
];

/// Axis values: mostly in the range most paths accept, else anything.
fn axis_number() -> impl Strategy<Value = f64> {
    prop_oneof![3 => 0.01..1.0f64, 2 => number()]
}

fn values() -> impl Strategy<Value = Value> {
    let span = |kind: &'static str| {
        // Sizes: small, or above the limit (a large allowed axis costs one validation per
        // value: the CLI tests and tests/sweep.rs cover those).
        let num =
            prop_oneof![8 => 0u64..6, 1 => Just(4294967295u64), 1 => (MAX_POINTS as u64 + 1)..=u64::from(u32::MAX)];
        (axis_number(), axis_number(), num)
            .prop_map(move |(start, stop, num)| json!({kind: {"start": start, "stop": stop, "num": num}}))
    };
    prop_oneof![
        prop::collection::vec(axis_number(), 0..5).prop_map(|v| json!({"list": v})),
        span("linspace"),
        span("logspace"),
        json_value(),
    ]
}

fn spec() -> impl Strategy<Value = Value> {
    let axis = (prop::sample::select(PATHS.to_vec()), values()).prop_map(|(p, v)| json!({"path": p, "values": v}));
    let base = prop_oneof![
        4 => prop::sample::select(vec!["case1", "case2", "line", "figure_eight"]).prop_map(Value::from),
        1 => Just(Value::from("case9")),
        1 => (prop::collection::vec(mutation(), 0..3)).prop_map(|ms| {
            let mut s = serde_json::to_value(rov_sim::Scenario::paper_case(1)).unwrap();
            for m in &ms {
                apply(&mut s, m);
            }
            s
        }),
    ];
    let ids = prop::sample::select(vec!["proposed_ftdo", "proposed_hgdo", "traditional_bsmc", "nope"]);
    let groups = prop::sample::select(vec!["iae", "kappa1", "est_max_ss", "settle_time", "speed"]);
    (
        base,
        (prop::collection::vec(axis, 4), prop_oneof![1 => Just(0usize), 6 => 1usize..4, 1 => Just(4usize)]).prop_map(
            |(mut axes, n)| {
                axes.truncate(n);
                axes
            },
        ),
        prop::option::of(prop::collection::vec(ids, 0..4)),
        prop::option::of(prop::collection::vec(groups, 0..4)),
    )
        .prop_map(|(base, axes, loops, metrics)| {
            let mut v = json!({"base": base, "axes": axes});
            if let Some(l) = loops {
                v["loops"] = json!(l);
            }
            if let Some(m) = metrics {
                v["metrics"] = json!(m);
            }
            v
        })
}

#[test]
fn sweep_specs_never_panic_and_validate_exactly() {
    let strategy = (spec(), text_edit());
    let (count, parsed, built, oracle) = (AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0));
    runner()
        .run(&strategy, |(doc, edit)| {
            count.fetch_add(1, Ordering::Relaxed);
            let bytes = edit_text(&doc.to_string(), edit);
            let Ok(text) = rov_sim::input::decode(&bytes) else { return Ok(()) };
            let spec = match sweep::spec_from_json(text) {
                Ok(s) => s,
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    return Ok(());
                }
            };
            parsed.fetch_add(1, Ordering::Relaxed);
            let counts: Vec<u64> = spec.axes.iter().map(|a| a.values.count()).collect();
            let size = counts.iter().try_fold(1u64, |p, c| p.checked_mul(*c));
            let result = Sweep::new(spec.clone());
            if let Ok(sw) = &result {
                built.fetch_add(1, Ordering::Relaxed);
                prop_assert!(sw.len() <= MAX_POINTS);
                prop_assert_eq!(Some(sw.len() as u64), size);
                prop_assert_eq!(
                    sw.csv_header().split(',').count(),
                    1 + sw.axis_values().len() + 3 + sw.metric_columns().len()
                );
                prop_assert!(!sw.loop_ids().is_empty());
                let last = sw.len() - 1;
                prop_assert!(sw.scenario(last).is_ok());
                prop_assert!(sw.scenario(sw.len()).is_err());
            } else if (1..=3).contains(&counts.len()) && size.is_none_or(|s| s > MAX_POINTS as u64) {
                prop_assert!(result.as_ref().unwrap_err().to_string().contains("at most 1000000"));
            }
            // The oracle, on small well-formed grids: one spec per point.
            let axes: Option<Vec<Vec<f64>>> = spec.axes.iter().map(|a| a.values.values().ok()).collect();
            let Some(axes) = axes.filter(|a| (1..=3).contains(&a.len()) && size.is_some_and(|s| s <= 6)) else {
                return Ok(());
            };
            oracle.fetch_add(1, Ordering::Relaxed);
            let n = size.unwrap() as usize;
            let every_point_valid = (0..n).all(|i| {
                let mut one = spec.clone();
                let mut rest = i;
                for k in (0..axes.len()).rev() {
                    one.axes[k].values = AxisValues::List(vec![axes[k][rest % axes[k].len()]]);
                    rest /= axes[k].len();
                }
                Sweep::new(one).is_ok()
            });
            prop_assert_eq!(result.is_ok(), every_point_valid, "{}", text);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    report(
        "sweep specs",
        count.into_inner(),
        &format!(
            "{} parsed, {} valid sweeps, {} checked against per-point validation",
            parsed.into_inner(),
            built.into_inner(),
            oracle.into_inner()
        ),
    );
}

/// The same oracle on grids built to hit the checks that combine fields: steps = t_end / dt
/// against the limit, the control period against dt and t_end, beside fields checked alone.
#[test]
fn axis_validation_is_exact_where_checks_combine() {
    let pools: [(&str, Vec<f64>); 6] = [
        ("integrator.dt", vec![1e-5, 1e-4, 1e-3, 2e-3, 0.1, 0.0, -1.0]),
        ("integrator.t_end", vec![1e-3, 0.5, 1.0, 100.0, 200.0, 1e4]),
        ("integrator.control_period", vec![1e-3, 2e-3, 1.5e-3, 0.5, 300.0]),
        ("plant.model_error", vec![-2.0, -0.5, 0.1, 3.0]),
        ("loops[0].observer.beta1", vec![0.4, 0.7, 1.0]),
        ("metrics.steady_window", vec![0.0, 0.5, 1.0, 1.5]),
    ];
    let pick = |(k, sel): (usize, Vec<usize>)| {
        let (path, pool) = &pools[k];
        let v: Vec<f64> = sel.iter().map(|i| pool[i % pool.len()]).collect();
        json!({"path": path, "values": {"list": v}})
    };
    let axis = (0..pools.len(), prop::collection::vec(any::<usize>(), 1..4)).prop_map(pick);
    // Up to three axes: a map's two and a third (a seed axis, or a third combined field).
    let strategy = prop::collection::vec(axis, 1..4);
    let (count, valid) = (AtomicU64::new(0), AtomicU64::new(0));
    runner()
        .run(&strategy, |axes| {
            count.fetch_add(1, Ordering::Relaxed);
            let text = json!({"base": "case1", "axes": axes}).to_string();
            let spec = sweep::spec_from_json(&text).unwrap();
            let result = Sweep::new(spec.clone());
            let lists: Vec<Vec<f64>> = spec.axes.iter().map(|a| a.values.values().unwrap()).collect();
            let n: usize = lists.iter().map(Vec::len).product();
            let every_point_valid = (0..n).all(|i| {
                let mut one = spec.clone();
                let mut rest = i;
                for k in (0..lists.len()).rev() {
                    one.axes[k].values = AxisValues::List(vec![lists[k][rest % lists[k].len()]]);
                    rest /= lists[k].len();
                }
                Sweep::new(one).is_ok()
            });
            prop_assert_eq!(result.is_ok(), every_point_valid, "{}", text);
            if result.is_ok() {
                valid.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    report(
        "sweep specs (combined checks)",
        count.into_inner(),
        &format!("{} valid; every case checked against per-point validation", valid.into_inner()),
    );
}
