//! Scenario files: presets round-trip, every invalid field is named with its range, unknown
//! fields are refused, and a valid but risky step gets a warning, then a clean divergence.

use rov_sim::config::{self, Scenario};
use rov_sim::validate::validate;
use rov_sim::{Simulation, Status};
use serde_json::{json, Value};

#[test]
fn every_preset_round_trips_through_json() {
    for name in Scenario::PRESETS {
        let s = Scenario::preset(name).unwrap();
        let text = s.to_json();
        let back = config::from_json(&text).unwrap();
        assert_eq!(s, back, "{name}");
        // And the text itself is stable: serialising again gives the same bytes.
        assert_eq!(text, back.to_json());
        assert!(validate(&s).errors.is_empty(), "{name}: {:?}", validate(&s).errors);
    }
    assert!(Scenario::preset("nope").is_none());
}

#[test]
fn presets_are_the_paper_cases() {
    let c1 = Scenario::preset("case1").unwrap();
    let c2 = Scenario::preset("case2").unwrap();
    assert_eq!((c1.plant.model_error, c2.plant.model_error), (0.1, 0.4));
    assert_eq!(c1.disturbance, rov_sim::disturbance::Disturbance::paper(1.0));
    assert_eq!(c2.disturbance, rov_sim::disturbance::Disturbance::paper(2.0));
    assert_eq!(c1.loops, c2.loops, "same gains in both cases");
    assert_eq!(c1.initial.eta, [1.8, 0.2, 0.0]);
    let ids: Vec<&str> = c1.loops.iter().map(|l| l.id.as_str()).collect();
    assert_eq!(ids, ["proposed_ftdo", "proposed_hgdo", "traditional_bsmc"]);
}

/// Applies `edit` to case 1's JSON and returns the validation errors as "path: message".
fn errors_after(edit: impl FnOnce(&mut Value)) -> Vec<String> {
    let mut v: Value = serde_json::from_str(&Scenario::paper_case(1).to_json()).unwrap();
    edit(&mut v);
    match config::from_json(&v.to_string()) {
        Err(e) => vec![e.to_string()],
        Ok(s) => validate(&s).errors.iter().map(|e| e.to_string()).collect(),
    }
}

#[test]
#[allow(clippy::type_complexity)]
fn each_invalid_field_gives_its_message() {
    let cases: Vec<(Box<dyn FnOnce(&mut Value)>, &str)> = vec![
        (
            Box::new(|v| v["loops"][0]["observer"]["beta1"] = json!(1.2)),
            "loops[0].observer.beta1: must be in (0.5, 1), got 1.2",
        ),
        (
            Box::new(|v| v["loops"][0]["observer"]["beta1"] = json!(0.5)),
            "loops[0].observer.beta1: must be in (0.5, 1), got 0.5",
        ),
        (
            Box::new(|v| v["loops"][0]["observer"]["beta2"] = json!(2.0)),
            "loops[0].observer.beta2: must be in (1, 2), got 2",
        ),
        (
            Box::new(|v| v["loops"][0]["observer"]["k2"][1] = json!(-1.0)),
            "loops[0].observer.k2[1]: must be ≥ 0, got -1",
        ),
        (Box::new(|v| v["loops"][1]["observer"]["k"][2] = json!(0.0)), "loops[1].observer.k[2]: must be > 0, got 0"),
        (
            Box::new(|v| v["loops"][0]["controller"]["lambda"] = json!(1.0)),
            "loops[0].controller.lambda: must be in (0, 1), got 1",
        ),
        (
            Box::new(|v| v["loops"][0]["controller"]["omega_n"] = json!(0.0)),
            "loops[0].controller.omega_n: must be > 0 (rad/s), got 0",
        ),
        (
            Box::new(|v| v["loops"][0]["controller"]["delta"] = json!(-0.01)),
            "loops[0].controller.delta: must be > 0, got -0.01",
        ),
        (
            Box::new(|v| v["loops"][0]["controller"]["k4"][0] = json!(-3.0)),
            "loops[0].controller.k4[0]: must be ≥ 0, got -3",
        ),
        (
            Box::new(|v| v["loops"][2]["controller"]["k5"][2] = json!(-1.0)),
            "loops[2].controller.k5[2]: must be ≥ 0, got -1",
        ),
        (Box::new(|v| v["integrator"]["dt"] = json!(0.0)), "integrator.dt: must be > 0 (s), got 0"),
        (Box::new(|v| v["integrator"]["t_end"] = json!(-5.0)), "integrator.t_end: must be > 0 (s), got -5"),
        (
            Box::new(|v| v["integrator"]["dt"] = json!(1e-6)),
            "integrator.dt: t_end / dt = 100000000 steps; at most 10000000 are allowed (use dt ≥ 0.00001 s or a shorter t_end)",
        ),
        (
            Box::new(|v| v["integrator"]["control_period"] = json!(0.0015)),
            "integrator.control_period: must be a whole multiple of dt = 0.001 s, got 0.0015 s (1.5 steps)",
        ),
        (
            Box::new(|v| v["integrator"]["control_period"] = json!(0.0005)),
            "integrator.control_period: must be in [dt, t_end] = [0.001, 100] s, got 0.0005",
        ),
        (Box::new(|v| v["plant"]["nominal"]["m"][0] = json!(0.0)), "plant.nominal.m[0]: must be > 0, got 0"),
        (Box::new(|v| v["plant"]["model_error"] = json!(-1.0)), "plant.model_error: must be > −1, got -1"),
        (Box::new(|v| v["reference"]["radius"] = json!(0.0)), "reference.radius: must be > 0, got 0"),
        (
            Box::new(|v| v["metrics"] = json!({"steady_window": 1.5})),
            "metrics.steady_window: must be in (0, 1], got 1.5",
        ),
        (Box::new(|v| v["recorder"]["every"] = json!(0)), "recorder.every: must be ≥ 1 (steps)"),
        (Box::new(|v| v["divergence_bound"] = json!(0.0)), "divergence_bound: must be > 0, got 0"),
        (
            Box::new(|v| v["loops"][1]["id"] = json!("proposed_ftdo")),
            "loops[1].id: must be unique, \"proposed_ftdo\" is used twice",
        ),
        (
            Box::new(|v| v["loops"][0]["id"] = json!("../etc")),
            "loops[0].id: must be 1–64 characters from A–Z a–z 0–9 _ -, got \"../etc\"",
        ),
        (Box::new(|v| v["loops"] = json!([])), "loops: must list 1 to 8 loops, got 0"),
        // Type errors come from the parser, with the path.
        (
            Box::new(|v| v["integrator"]["dt"] = json!("fast")),
            "integrator.dt: invalid type: string \"fast\", expected f64",
        ),
        (
            Box::new(|v| v["loops"][0]["observer"]["type"] = json!("kalman")),
            "loops[0].observer.type: unknown variant `kalman`, expected one of `none`, `ftdo`, `hgdo`",
        ),
        (
            Box::new(|v| v["loops"][0]["controller"]["k1"] = json!([1.0, 2.0])),
            "loops[0].controller.k1: invalid length 2, expected an array of length 3",
        ),
        (Box::new(|v| v["reference"]["rate"] = json!(null)), "reference.rate: invalid type: null, expected f64"),
        (Box::new(|v| v["disturbance"] = json!({"type": "zero", "scale": 1})), "disturbance: unknown field `scale`"),
        (
            Box::new(|v| v["loops"][2]["observer"] = json!({"type": "none", "k": [1, 1, 1]})),
            "loops[2].observer: unknown field `k`",
        ),
        (
            Box::new(|v| {
                v["disturbance"] =
                    json!({"type": "sinusoids", "dofs": [{}, {}, {"terms": [{"amplitude": 1, "frequency": "x"}]}]})
            }),
            "disturbance.dofs[2].terms[0].frequency: invalid type: string \"x\", expected f64",
        ),
        (
            Box::new(|v| v["loops"][0]["controller"]["compensation"] = json!("sometimes")),
            "loops[0].controller.compensation: unknown variant `sometimes`, expected `literal` or `active`",
        ),
    ];
    for (edit, expected) in cases {
        let errs = errors_after(edit);
        // Parser errors also carry "at line L column C" for people editing files.
        assert!(errs.len() == 1 && errs[0].starts_with(expected), "{errs:?} vs {expected}");
    }
}

#[test]
fn all_problems_are_listed_not_only_the_first() {
    let errs = errors_after(|v| {
        v["integrator"]["dt"] = json!(-1.0);
        v["loops"][0]["observer"]["beta1"] = json!(3.0);
        v["loops"][2]["controller"]["k1"][0] = json!(-1.0);
    });
    assert_eq!(errs.len(), 3, "{errs:?}");
}

#[test]
fn unknown_fields_are_rejected() {
    for (path, expected) in [
        (
            vec!["integrator"],
            "integrator.colour: unknown field `colour`, expected one of `method`, `dt`, `t_end`, `control_period`",
        ),
        (
            vec!["loops", "0", "observer"],
            "loops[0].observer.colour: unknown field `colour`, expected one of `k1`, `k2`, `beta1`, `beta2`",
        ),
        (vec![], "colour: unknown field `colour`"),
    ] {
        let errs = errors_after(|v| {
            let mut node = v;
            for p in &path {
                node = match p.parse::<usize>() {
                    Ok(i) => &mut node[i],
                    Err(_) => &mut node[*p],
                };
            }
            node["colour"] = json!("red");
        });
        assert_eq!(errs.len(), 1);
        assert!(errs[0].starts_with(expected), "{} vs {expected}", errs[0]);
    }
}

#[test]
fn huge_and_tiny_numbers_read_in_scientific_notation() {
    // Rust prints 1e308 as 309 digits and 1e-300 as 301; a message must stay readable, and
    // t_end / dt overflowing to infinity must not read "inf steps".
    let e = errors_after(|v| {
        v["plant"]["model_error"] = json!(-1e308);
        v["integrator"]["t_end"] = json!(1e308);
        v["integrator"]["dt"] = json!(1e-300);
        v["metrics"]["band"] = json!(-1e-300);
    });
    assert_eq!(
        e,
        [
            "plant.model_error: must be > −1, got -1e308",
            "integrator.dt: t_end / dt = more than 1.8e308 steps; at most 10000000 are allowed (use dt ≥ 1e301 s or a shorter t_end)",
            "metrics.band: must be > 0, got -1e-300",
        ]
    );
    let e = errors_after(|v| {
        v["integrator"]["t_end"] = json!(1e20);
        v["integrator"]["dt"] = json!(0.5);
    });
    assert_eq!(
        e,
        ["integrator.dt: t_end / dt = 2.000e20 steps; at most 10000000 are allowed (use dt ≥ 10000000000000 s or a shorter t_end)"]
    );
    let e = errors_after(|v| v["loops"][0]["id"] = json!("é".repeat(100_000)));
    assert!(
        e[0].starts_with("loops[0].id: must be 1–64 characters") && e[0].ends_with("… (100000 characters)"),
        "{e:?}"
    );
    assert!(e[0].len() < 300, "{} bytes", e[0].len());
    for m in e {
        assert!(!m.contains("inf"), "{m}");
    }
}

#[test]
fn non_finite_numbers_from_code_are_refused() {
    // JSON cannot carry NaN, but a struct built in code (or from JS) can.
    let mut s = Scenario::paper_case(1);
    s.reference = rov_sim::reference::Reference::Circle(rov_sim::reference::Circle {
        center: [0.0, 0.0],
        radius: f64::NAN,
        rate: 0.25,
        heading_offset: 0.0,
    });
    s.initial.nu[1] = f64::INFINITY;
    let errs: Vec<String> = validate(&s).errors.iter().map(|e| e.to_string()).collect();
    assert_eq!(
        errs,
        ["initial.nu[1]: must be a finite number, got inf", "reference.radius: must be a finite number > 0, got NaN"]
    );
    assert!(Simulation::new(s).is_err());
}

#[test]
fn large_step_warns_then_diverges_cleanly() {
    // HGDO yaw rate in closed loop 1/(K·m33·(1 + μ)) = 1044 1/s: RK4 is stable below
    // 2.785/1044 = 2.67 ms.
    let mut s = Scenario::paper_case(1);
    s.loops = vec![s.loops[1].clone()];
    s.integrator.dt = 0.005;
    s.recorder.every = 1;
    let report = validate(&s);
    assert!(report.errors.is_empty());
    let w: Vec<String> = report.warnings.iter().map(|w| w.to_string()).collect();
    assert!(w.iter().any(|w| w.contains("HGDO yaw channel") && w.contains("2.669e-3 s")), "{w:?}");
    let mut sim = Simulation::new(s).unwrap();
    sim.run();
    let Status::Diverged { t, cause } = sim.status() else { panic!("expected divergence, got {:?}", sim.status()) };
    assert!(t < 1.0, "diverged late: {t}");
    assert!(cause.starts_with("loop proposed_hgdo: "), "{cause}");
    // What came before is kept, finite, and ends before the divergence.
    let rec = sim.loops()[0].recorder().unwrap();
    let time = rec.channel("t").unwrap();
    assert!(!time.is_empty() && *time.last().unwrap() < t);
    assert!(rec.channels().all(|(_, c)| c.iter().all(|v| v.is_finite())));
    let m = sim.metrics();
    assert!(matches!(m[0].status, Status::Diverged { .. }));
    assert!(m[0].max_abs_error_ss.is_none(), "the steady-state window was never reached");
    // The state kept is the last one reached, x_k, bit for bit that of a run stopped there,
    // not the step that diverged.
    let (k, kept) = (sim.loops()[0].steps_done(), sim.loops()[0].state());
    assert!(kept.iter().all(|v| v.is_finite()), "{kept:?}");
    let mut again = Simulation::new(sim.scenario().clone()).unwrap();
    again.step(k);
    assert_eq!(again.loops()[0].steps_done(), k);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&again.loops()[0].state()), bits(&kept));

    // At 2 ms the same loop runs; well above, it must not.
    for (dt, ok) in [(0.002, true), (0.01, false)] {
        let mut s = Scenario::paper_case(1);
        s.loops = vec![s.loops[1].clone()];
        s.integrator.dt = dt;
        let mut sim = Simulation::new(s).unwrap();
        assert_eq!(sim.run() == Status::Finished, ok, "dt = {dt}");
    }
}

/// RK4's step limit on `x' = −x` (the real-axis root of |R(z)| = 1).
const RK4_REAL_LIMIT: f64 = 2.785293563;

#[test]
fn hgdo_step_limit_counts_the_model_error() {
    // In closed loop the HGDO's yaw error decays at 1/(K·m33·(1 + μ)) (observer::hgdo), so
    // RK4's limit is 2.785·K·m33·(1 + μ): 2.669 ms in case 1, 3.397 ms in case 2. Just below
    // it (and at the 2.5 ms and 3 ms that used to warn) no warning and the run finishes; 2 %
    // above it, where |R(h·λ)| = 1.09 per step, it warns and the yaw mode blows up.
    let warned = |s: &Scenario| {
        let r = validate(s);
        assert!(r.errors.is_empty(), "{:?}", r.errors);
        r.warnings.iter().any(|w| w.message.contains("HGDO yaw channel"))
    };
    for (case, mu) in [(1u8, 0.1), (2, 0.4)] {
        let limit = RK4_REAL_LIMIT * 0.001 * 0.871 * (1.0 + mu);
        let old = if case == 1 { 0.0025 } else { 0.003 };
        for (dt, above) in [(old, false), (0.99 * limit, false), (1.02 * limit, true)] {
            let mut s = Scenario::paper_case(case);
            s.loops = vec![s.loops[1].clone()];
            s.integrator.dt = dt;
            assert_eq!(warned(&s), above, "case {case}, dt = {dt}");
            let status = Simulation::new(s).unwrap().run();
            if above {
                assert!(matches!(status, Status::Diverged { .. }), "case {case}, dt = {dt}: {status:?}");
            } else {
                assert_eq!(status, Status::Finished, "case {case}, dt = {dt}");
            }
        }
    }
}

#[test]
fn sampled_controller_holds_its_output() {
    let mut s = Scenario::paper_case(1);
    s.integrator.t_end = 2.0;
    s.integrator.control_period = Some(0.01);
    s.recorder.every = 1;
    let mut sim = Simulation::new(s).unwrap();
    assert_eq!(sim.run(), Status::Finished);
    for l in sim.loops() {
        let tau = l.recorder().unwrap().channel("tau_u").unwrap();
        for (k, w) in tau.windows(2).enumerate() {
            // Within a period the applied τ is constant; at each sample it may change.
            if (k + 1) % 10 != 0 {
                assert_eq!(w[0], w[1], "{} step {k}", l.id());
            }
        }
        assert!(tau.windows(2).filter(|w| w[0] != w[1]).count() > 150, "{}", l.id());
    }
}

#[test]
fn a_field_name_with_brackets_is_named_not_a_panic() {
    // Error paths are split at `.` and `name[i]` to find the tagged enum an error sits in; a
    // key may hold `[` itself (found by the fuzz suite: slicing the segment "x[" panicked).
    let base = Scenario::paper_case(1).to_json();
    for key in ["x[", "[", "a[b", "a[1", "é["] {
        for text in [
            base.replacen("\"plant\": {", &format!("\"plant\": {{\"{key}\": 1, "), 1),
            base.replacen("\"plant\": {", &format!("\"{key}\": {{\"a\": [1, "), 1),
            format!("{{\"{key}\": [1,"),
            format!("{{\"loops\": [{{\"{key}\": "),
        ] {
            let e = config::from_json(&text).unwrap_err();
            assert!(!e.message.is_empty(), "{key:?}");
        }
    }
}

/// The tagged config enums (`{"type": …}`) are read by src/tagged.rs, not serde's derive; a
/// file and the wasm API (a JS object, read as a `Value`) must get serde's own wording, at
/// the same paths, for the tag's mistakes and for mistakes inside the payload (those that a
/// `Value` does not keep, duplicate keys, included).
#[test]
fn tagged_enum_errors_keep_serde_wording_from_text_and_from_values() {
    let base = Scenario::paper_case(1).to_json();
    let ctrl = r#""type": "proposed","#;
    assert!(base.contains(ctrl));
    let text_error = |text: &str| {
        let e = config::from_json(text).unwrap_err();
        (e.path, e.message.split(" at line ").next().unwrap().to_string())
    };
    let value_error = |v: &Value| {
        let e = config::from_value(v).unwrap_err();
        (e.path, e.message)
    };
    let at = |p: &str, m: &str| (p.to_string(), m.to_string());
    let ctl = "loops[0].controller";
    // Duplicates exist only in text.
    assert_eq!(
        text_error(&base.replacen(ctrl, &format!("{ctrl} \"k3\": [1, 1, 1],"), 1)),
        at(ctl, "duplicate field `k3`")
    );
    assert_eq!(text_error(&base.replacen(ctrl, &format!("{ctrl} {ctrl}"), 1)), at(ctl, "duplicate field `type`"));
    for (edit, want) in [
        (
            Box::new(|v: &mut Value| drop(v["loops"][0]["controller"].as_object_mut().unwrap().remove("type")))
                as Box<dyn Fn(&mut Value)>,
            at(ctl, "missing field `type`"),
        ),
        (
            Box::new(|v: &mut Value| v["loops"][0]["controller"]["type"] = json!("foo")),
            at(&format!("{ctl}.type"), "unknown variant `foo`, expected `proposed` or `traditional`"),
        ),
        (
            Box::new(|v: &mut Value| v["loops"][0]["controller"] = json!("proposed")),
            at(ctl, "invalid type: string \"proposed\", expected internally tagged enum ControllerConfig"),
        ),
        (
            Box::new(|v: &mut Value| v["loops"][0]["controller"]["k3"] = json!("x")),
            at(&format!("{ctl}.k3"), "invalid type: string \"x\", expected an array of length 3"),
        ),
        (
            Box::new(|v: &mut Value| v["loops"][0]["observer"]["nope"] = json!(1)),
            at("loops[0].observer.nope", "unknown field `nope`, expected one of `k1`, `k2`, `beta1`, `beta2`"),
        ),
    ] {
        let mut v: Value = serde_json::from_str(&base).unwrap();
        edit(&mut v);
        assert_eq!(text_error(&v.to_string()), want, "from text");
        assert_eq!(value_error(&v), want, "from a value");
    }
}
