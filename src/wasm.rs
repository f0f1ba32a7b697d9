//! The JavaScript API: a thin wasm-bindgen layer over the core, with no logic of its own.
//!
//! Every function returns a value or throws a JS `Error` whose message is the core's
//! validation message (`"path: what is allowed"`); no input reaches a panic, and
//! `console_error_panic_hook` is installed only to report bugs. Results cross the boundary as
//! plain objects (JSON-compatible: `null` for absent values) and channels as `Float64Array`
//! **copies**: they stay valid after `free()` and after further steps. TypeScript types for
//! configs and results are generated from the Rust types (tsify) into the package's `.d.ts`.

use crate::claims;
use crate::config::{self, ConfigError, Scenario};
use crate::control::Compensation;
use crate::sim::recorder;
use crate::validate::{validate as validate_scenario, Report};
use crate::{SimOptions, Simulation, Status};
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

/// A JSON view of a JS value. Configs go through it because serde-wasm-bindgen visits only a
/// struct's known fields (so it cannot refuse unknown ones) and its errors lose the path. JSON
/// has no NaN or ±Infinity: they become the strings "NaN", "Infinity", "-Infinity", which the
/// parser then refuses by name; `undefined` becomes `null`.
fn js_to_json(v: &JsValue, depth: usize) -> Result<serde_json::Value, ConfigError> {
    use serde_json::Value;
    if depth > 64 {
        return Err(ConfigError { path: String::new(), message: "nested more than 64 levels deep".into() });
    }
    if v.is_null() || v.is_undefined() {
        return Ok(Value::Null);
    }
    if let Some(b) = v.as_bool() {
        return Ok(Value::Bool(b));
    }
    if let Some(x) = v.as_f64() {
        return Ok(match serde_json::Number::from_f64(x) {
            // Whole numbers stay integers so that `every: 10` still reads as a u64.
            Some(_) if x.fract() == 0.0 && x.abs() < 9.007_199_254_740_992e15 => {
                if x >= 0.0 {
                    Value::from(x as u64)
                } else {
                    Value::from(x as i64)
                }
            }
            Some(n) => Value::Number(n),
            None => Value::String(format!("{x}").replace("inf", "Infinity")),
        });
    }
    if let Some(s) = v.as_string() {
        return Ok(Value::String(s));
    }
    if js_sys::Array::is_array(v) {
        let a: &js_sys::Array = v.unchecked_ref();
        return a.iter().map(|e| js_to_json(&e, depth + 1)).collect::<Result<Vec<_>, _>>().map(Value::Array);
    }
    if v.is_object() && !v.is_function() {
        let mut map = serde_json::Map::new();
        for entry in js_sys::Object::entries(v.unchecked_ref()).iter() {
            let pair: js_sys::Array = entry.unchecked_into();
            let key = pair.get(0).as_string().unwrap_or_default();
            map.insert(key, js_to_json(&pair.get(1), depth + 1)?);
        }
        return Ok(Value::Object(map));
    }
    Err(ConfigError {
        path: String::new(),
        message: format!("expected a JSON-like value, got {}", v.js_typeof().as_string().unwrap_or_default()),
    })
}

fn scenario_from_js(v: &JsValue) -> Result<Scenario, ConfigError> {
    config::from_value(&js_to_json(v, 0)?)
}

fn from_js<T: DeserializeOwned>(v: &JsValue) -> Result<T, ConfigError> {
    let j = js_to_json(v, 0)?;
    serde_path_to_error::deserialize(&j)
        .map_err(|e| ConfigError { path: config::clean_path(&e.path().to_string()), message: e.inner().to_string() })
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// Milliseconds from `performance.now()` in a window, a worker or Node; 0 where absent.
fn now_ms() -> f64 {
    js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map_or(0.0, |p| p.now())
}

/// A running scenario: every loop of the config, stepped together.
#[wasm_bindgen(js_name = Simulation)]
pub struct WasmSimulation {
    inner: Simulation,
    elapsed_ms: f64,
}

#[wasm_bindgen(js_class = Simulation)]
impl WasmSimulation {
    /// Validates `config` and sets every loop at t = 0. Throws an `Error` naming the first bad
    /// field; warnings (e.g. a step above a block's stability limit) go to `console.warn`.
    #[wasm_bindgen(constructor)]
    pub fn new(#[wasm_bindgen(unchecked_param_type = "Scenario")] config: JsValue) -> Result<WasmSimulation, JsError> {
        Self::create(config, true)
    }

    /// Like the constructor, but keeps metrics only (no channels), as sweeps do.
    #[wasm_bindgen(js_name = metricsOnly)]
    pub fn metrics_only(
        #[wasm_bindgen(unchecked_param_type = "Scenario")] config: JsValue,
    ) -> Result<WasmSimulation, JsError> {
        Self::create(config, false)
    }

    fn create(config: JsValue, record: bool) -> Result<WasmSimulation, JsError> {
        let scenario = scenario_from_js(&config).map_err(err)?;
        let inner = Simulation::with_options(scenario, SimOptions { record }).map_err(err)?;
        for w in inner.warnings() {
            web_sys::console::warn_1(&JsValue::from_str(&format!("rov-sim: {w}")));
        }
        Ok(Self { inner, elapsed_ms: 0.0 })
    }

    /// Advances every running loop by up to `n` steps (a whole number ≥ 0); returns the status.
    #[wasm_bindgen(unchecked_return_type = "Status")]
    pub fn step(&mut self, n: f64) -> Result<JsValue, JsError> {
        if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0 && n <= 9.007_199_254_740_991e15) {
            return Err(JsError::new(&format!("step(n): n must be a whole number ≥ 0, got {n}")));
        }
        let t0 = now_ms();
        let status = self.inner.step(n as u64);
        self.elapsed_ms += now_ms() - t0;
        to_js(&status)
    }

    /// Runs to the end; returns the status.
    #[wasm_bindgen(unchecked_return_type = "Status")]
    pub fn run(&mut self) -> Result<JsValue, JsError> {
        let t0 = now_ms();
        let status = self.inner.run();
        self.elapsed_ms += now_ms() - t0;
        to_js(&status)
    }

    /// Simulated time reached (s).
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f64 {
        self.inner.time()
    }

    #[wasm_bindgen(getter, js_name = stepsDone)]
    pub fn steps_done(&self) -> f64 {
        self.inner.steps_done() as f64
    }

    #[wasm_bindgen(getter, js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.inner.total_steps() as f64
    }

    /// Wall-clock milliseconds spent in `step` and `run` so far (`performance.now()`).
    #[wasm_bindgen(getter, js_name = elapsedMs)]
    pub fn elapsed_ms(&self) -> f64 {
        self.elapsed_ms
    }

    /// `running`, `finished`, or `diverged` with the time and cause.
    #[wasm_bindgen(getter, unchecked_return_type = "Status")]
    pub fn status(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.status())
    }

    /// Metrics of every loop, in config order (a plain object each; a fresh copy per call).
    #[wasm_bindgen(unchecked_return_type = "LoopMetrics[]")]
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        to_js(&self.inner.metrics())
    }

    /// Per-loop status, in config order.
    #[wasm_bindgen(js_name = loopStatus, unchecked_return_type = "Status[]")]
    pub fn loop_status(&self) -> Result<JsValue, JsError> {
        let v: Vec<Status> = self.inner.loops().iter().map(|l| l.status().clone()).collect();
        to_js(&v)
    }

    #[wasm_bindgen(js_name = loopIds)]
    pub fn loop_ids(&self) -> Vec<String> {
        self.inner.loops().iter().map(|l| l.id().to_string()).collect()
    }

    /// Recorded channel names of a loop, in CSV column order.
    #[wasm_bindgen(js_name = channelNames)]
    pub fn channel_names(&self, loop_id: &str) -> Result<Vec<String>, JsError> {
        Ok(self.find(loop_id)?.channel_names().into_iter().map(String::from).collect())
    }

    /// One recorded channel as a new `Float64Array` (a copy of the samples so far).
    pub fn channel(&self, loop_id: &str, name: &str) -> Result<js_sys::Float64Array, JsError> {
        let l = self.find(loop_id)?;
        let rec = l
            .recorder()
            .ok_or_else(|| JsError::new("this simulation keeps metrics only (metricsOnly): no channels"))?;
        let data = rec.channel(name).ok_or_else(|| {
            JsError::new(&format!("loop {loop_id:?} has no channel {name:?}; it has {}", l.channel_names().join(", ")))
        })?;
        Ok(js_sys::Float64Array::from(data))
    }

    /// Warnings of the config (also sent to `console.warn` on construction).
    #[wasm_bindgen(unchecked_return_type = "ConfigWarning[]")]
    pub fn warnings(&self) -> Result<JsValue, JsError> {
        to_js(self.inner.warnings())
    }

    /// The validated config, with defaults filled in.
    #[wasm_bindgen(unchecked_return_type = "Scenario")]
    pub fn scenario(&self) -> Result<JsValue, JsError> {
        to_js(self.inner.scenario())
    }

    fn find(&self, loop_id: &str) -> Result<&dyn crate::sim::simulation::LoopRun, JsError> {
        self.inner.get(loop_id).ok_or_else(|| {
            let ids: Vec<&str> = self.inner.loops().iter().map(|l| l.id()).collect();
            JsError::new(&format!("unknown loop {loop_id:?}; loops are {}", ids.join(", ")))
        })
    }
}

/// A parameter sweep (see the `sweep` module): validated on construction, run point by point so
/// that a pool of workers can share the grid.
#[wasm_bindgen(js_name = Sweep)]
pub struct WasmSweep {
    inner: crate::sweep::Sweep,
}

#[wasm_bindgen(js_class = Sweep)]
impl WasmSweep {
    /// Checks the spec and every grid point; throws an `Error` naming the field.
    #[wasm_bindgen(constructor)]
    pub fn new(#[wasm_bindgen(unchecked_param_type = "SweepSpec")] spec: JsValue) -> Result<WasmSweep, JsError> {
        let spec = crate::sweep::spec_from_value(js_to_json(&spec, 0).map_err(err)?).map_err(err)?;
        Ok(Self { inner: crate::sweep::Sweep::new(spec).map_err(err)? })
    }

    /// Number of grid points.
    #[wasm_bindgen(getter)]
    pub fn size(&self) -> usize {
        self.inner.len()
    }

    /// The values of each axis.
    #[wasm_bindgen(js_name = axisValues, unchecked_return_type = "number[][]")]
    pub fn axis_values(&self) -> Result<JsValue, JsError> {
        to_js(self.inner.axis_values())
    }

    /// Names of the metric columns of every row.
    #[wasm_bindgen(js_name = metricColumns)]
    pub fn metric_columns(&self) -> Vec<String> {
        self.inner.metric_columns().to_vec()
    }

    fn check(&self, i: usize) -> Result<(), JsError> {
        if i < self.inner.len() {
            Ok(())
        } else {
            Err(JsError::new(&format!("point index {i} out of range: the grid has {} points", self.inner.len())))
        }
    }

    /// Axis values at point `i`.
    pub fn point(&self, i: usize) -> Result<Vec<f64>, JsError> {
        self.check(i)?;
        Ok(self.inner.point(i))
    }

    /// The full scenario at point `i` (to open it in the main view).
    #[wasm_bindgen(unchecked_return_type = "Scenario")]
    pub fn scenario(&self, i: usize) -> Result<JsValue, JsError> {
        self.check(i)?;
        to_js(&self.inner.scenario(i).map_err(err)?)
    }

    /// Runs point `i`: `{rows, csv}`, one row per loop, and the same rows as CSV lines (each
    /// ending in a newline) exactly as `rov-sim sweep` writes them.
    #[wasm_bindgen(js_name = runPoint, unchecked_return_type = "PointResult")]
    pub fn run_point(&self, i: usize) -> Result<JsValue, JsError> {
        self.check(i)?;
        let rows = self.inner.run_point(i);
        let csv = rows.iter().map(|r| self.inner.csv_line(r) + "\n").collect();
        to_js(&crate::sweep::PointResult { rows, csv })
    }

    /// The CSV header line, as `rov-sim sweep` writes it.
    #[wasm_bindgen(js_name = csvHeader)]
    pub fn csv_header(&self) -> String {
        self.inner.csv_header()
    }
}

/// Names of the presets.
#[wasm_bindgen]
pub fn presets() -> Vec<String> {
    Scenario::PRESETS.iter().map(|s| s.to_string()).collect()
}

/// A preset scenario by name (`case1`, `case2`, …).
#[wasm_bindgen(unchecked_return_type = "Scenario")]
pub fn preset(name: &str) -> Result<JsValue, JsError> {
    let s = Scenario::preset(name).ok_or_else(|| {
        JsError::new(&format!("unknown preset {name:?}; choose one of {}", Scenario::PRESETS.join(", ")))
    })?;
    to_js(&s)
}

/// Every problem with a config (not only the first), and its warnings.
#[wasm_bindgen(unchecked_return_type = "Report")]
pub fn validate(#[wasm_bindgen(unchecked_param_type = "Scenario")] config: JsValue) -> Result<JsValue, JsError> {
    let report = match scenario_from_js(&config) {
        Ok(s) => validate_scenario(&s),
        Err(e) => Report { errors: vec![e], warnings: vec![] },
    };
    to_js(&report)
}

/// Runs the paper's three loops in both cases and checks its five claims; claims 1–4 on `case`
/// (1 or 2), with the compensation reading `"literal"` (default) or `"active"`.
#[wasm_bindgen(js_name = checkClaims, unchecked_return_type = "ClaimsReport")]
pub fn check_claims(
    case: u8,
    #[wasm_bindgen(unchecked_param_type = "Compensation | undefined")] compensation: JsValue,
) -> Result<JsValue, JsError> {
    if case != 1 && case != 2 {
        return Err(JsError::new(&format!("case: must be 1 or 2, got {case}")));
    }
    let reading = if compensation.is_undefined() || compensation.is_null() {
        Compensation::Literal
    } else {
        from_js::<Compensation>(&compensation).map_err(|e| JsError::new(&format!("compensation: {}", e.message)))?
    };
    to_js(&claims::check(case, reading))
}

/// Eq 26's sufficient stability conditions for the proposed controller's gains (the
/// `controller` object of a loop with `type: "proposed"`), without running anything.
#[wasm_bindgen(js_name = stabilityConditions, unchecked_return_type = "StabilityConditions")]
pub fn stability_conditions(
    #[wasm_bindgen(unchecked_param_type = "CfBsmcGains")] gains: JsValue,
) -> Result<JsValue, JsError> {
    let mut j = js_to_json(&gains, 0).map_err(err)?;
    if let Some(o) = j.as_object_mut() {
        o.remove("type");
    }
    let g: crate::control::CfBsmcGains =
        serde_path_to_error::deserialize(&j).map_err(|e| JsError::new(&format!("{}: {}", e.path(), e.inner())))?;
    to_js(&crate::control::StabilityConditions::of(&g))
}

/// The unit of a recorded channel, e.g. `"m"` for `e_x`.
#[wasm_bindgen(js_name = channelUnit)]
pub fn channel_unit(name: &str) -> String {
    recorder::unit(name).to_string()
}

/// Bytes of wasm linear memory now (it grows, never shrinks): for leak checks.
#[wasm_bindgen(js_name = memoryBytes)]
pub fn memory_bytes() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        (core::arch::wasm32::memory_size::<0>() * 65536) as f64
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        0.0
    }
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Streaming, for the page's live plots: a run's new samples while it steps, all channels of a
/// loop in one copy (one boundary crossing and one transferable buffer per chunk, instead of
/// one `channel` call per channel).
#[wasm_bindgen(js_class = Simulation)]
impl WasmSimulation {
    /// Samples recorded so far by loop `loop_id` (0 for a metrics-only simulation).
    #[wasm_bindgen(js_name = recordedLength)]
    pub fn recorded_length(&self, loop_id: &str) -> Result<usize, JsError> {
        Ok(self.find(loop_id)?.recorder().map_or(0, |r| r.len()))
    }

    /// Samples `start..recordedLength(loop_id)` of every channel of loop `loop_id`, channel after
    /// channel in `channelNames` order, as one new `Float64Array` of
    /// `channels × (recordedLength − start)` values (a copy: exact bits, valid after `free()`).
    /// Concatenating the chunks of successive calls gives what `channel` returns at the end.
    #[wasm_bindgen(js_name = channelsSince)]
    pub fn channels_since(&self, loop_id: &str, start: usize) -> Result<js_sys::Float64Array, JsError> {
        let rec = self
            .find(loop_id)?
            .recorder()
            .ok_or_else(|| JsError::new("this simulation keeps metrics only (metricsOnly): no channels"))?;
        let len = rec.len();
        if start > len {
            return Err(JsError::new(&format!("channelsSince: start must be ≤ {len} (samples recorded), got {start}")));
        }
        let n = len - start;
        let out = js_sys::Float64Array::new_with_length((n * rec.names().len()) as u32);
        for (k, (_, data)) in rec.channels().enumerate() {
            out.subarray((k * n) as u32, ((k + 1) * n) as u32).copy_from(&data[start..]);
        }
        Ok(out)
    }
}
