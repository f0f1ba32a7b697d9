//! Shared pieces of the property/fuzz suites: the case count, the report line, and JSON
//! strategies with the values that break parsers (huge, tiny, negative zero, integers past
//! 2⁵³ and u64, odd strings).

#![allow(dead_code)]

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use serde_json::Value;
use std::io::Write;

/// Cases per surface: `PROPTEST_CASES` (default 10⁴; the README's 10⁶ command sets it).
pub fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000)
}

/// The generator's seed: `FUZZ_SEED` (a whole number), else a fixed one, so that `make test`
/// is reproducible; `make fuzz` passes a fresh seed and prints it.
pub fn seed() -> u64 {
    std::env::var("FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x0072_6f76_2d73_696d)
}

pub fn runner() -> TestRunner {
    use proptest::test_runner::{RngAlgorithm, TestRng};
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed().to_le_bytes());
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &bytes);
    TestRunner::new_with_rng(Config { cases: cases(), failure_persistence: None, ..Config::default() }, rng)
}

/// Prints the count past the test harness's capture (straight to the process's stderr), so
/// `cargo test` shows it.
pub fn report(surface: &str, cases: u64, detail: &str) {
    let _ = writeln!(
        std::io::stderr(),
        "fuzz {surface}: {cases} cases (seed {}), no panic, hang or abort ({detail})",
        seed()
    );
}

/// Numbers a config may hold, weighted towards the edges.
pub fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => any::<f64>(),
        4 => -10.0..10.0f64,
        3 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 0.5, 0.7, 1.25, 2.0, 3.0, 20.0, 200.0, 1e-3, 1e-5, 1e-9, 1e9, 1e17, 1e300, -1e300,
            f64::MAX, f64::MIN, f64::MIN_POSITIVE, 5e-324, 4294967295.0, 4294967296.0, 9007199254740993.0,
        ]),
    ]
}

pub fn json_leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        number().prop_filter_map("finite", |x| serde_json::Number::from_f64(x).map(Value::Number)),
        "[a-z_]{0,12}".prop_map(Value::String),
        any::<String>().prop_map(Value::String),
    ]
}

pub fn json_value() -> impl Strategy<Value = Value> {
    json_leaf().prop_recursive(4, 40, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::btree_map("[a-z_]{1,10}", inner, 0..6)
                .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

/// One change to a JSON document: `path` picks a node (each number chooses among a node's
/// children), `kind` what happens there.
#[derive(Clone, Debug)]
pub struct Mutation {
    pub path: Vec<usize>,
    pub kind: u8,
    pub value: Value,
    pub key: String,
    pub number: f64,
}

pub fn mutation() -> impl Strategy<Value = Mutation> {
    (prop::collection::vec(any::<usize>(), 1..7), 0u8..9, json_value(), "[a-z_]{1,12}", number())
        .prop_map(|(path, kind, value, key, number)| Mutation { path, kind, value, key, number })
}

/// Applies `m` to `doc`: replace the node, remove it from its parent, add a key, repeat an
/// array's element 100 times, empty a container, or (kinds 5–8, the most common) set the
/// first number at or below the node to another number.
pub fn apply(doc: &mut Value, m: &Mutation) {
    if m.kind >= 5 {
        return set_number(doc, &m.path, m.number);
    }
    let mut node = doc;
    for (depth, sel) in m.path.iter().enumerate() {
        let last = depth + 1 == m.path.len();
        let len = match &*node {
            Value::Object(o) => o.len(),
            Value::Array(a) => a.len(),
            _ => 0,
        };
        if len == 0 {
            break;
        }
        let i = sel % len;
        if last && m.kind == 1 {
            match node {
                Value::Object(o) => {
                    let k = o.keys().nth(i).cloned().unwrap();
                    o.remove(&k);
                }
                Value::Array(a) => {
                    a.remove(i);
                }
                _ => {}
            }
            return;
        }
        node = match node {
            Value::Object(o) => o.values_mut().nth(i).unwrap(),
            Value::Array(a) => &mut a[i],
            _ => unreachable!(),
        };
    }
    match m.kind {
        2 => {
            if let Value::Object(o) = node {
                o.insert(m.key.clone(), m.value.clone());
            }
        }
        3 => {
            if let Value::Array(a) = node {
                if let Some(x) = a.first().cloned() {
                    a.extend(std::iter::repeat_n(x, 100));
                }
            }
        }
        4 => match node {
            Value::Array(a) => a.clear(),
            Value::Object(o) => o.clear(),
            _ => *node = Value::Null,
        },
        _ => *node = m.value.clone(),
    }
}

/// Walks down from `node` choosing children by `path` (cyclically) to a number and sets it.
fn set_number(node: &mut Value, path: &[usize], x: f64) {
    descend(node, path, 0, x)
}

fn descend(node: &mut Value, path: &[usize], depth: usize, x: f64) {
    let sel = path[depth % path.len()];
    match node {
        Value::Number(_) => {
            if let Some(n) = serde_json::Number::from_f64(x) {
                *node = Value::Number(n);
            }
        }
        Value::Object(o) if !o.is_empty() && depth < 32 => {
            let n = o.len();
            descend(o.values_mut().nth(sel % n).unwrap(), path, depth + 1, x)
        }
        Value::Array(a) if !a.is_empty() && depth < 32 => {
            let n = a.len();
            descend(&mut a[sel % n], path, depth + 1, x)
        }
        _ => {}
    }
}

/// A change to the text itself: none (most), cut at a byte, a byte inserted or changed, a
/// byte-order mark (UTF-8 or UTF-16) in front, deep nesting around it, an out-of-range
/// number, a trailing comma.
pub fn text_edit() -> impl Strategy<Value = (u8, usize, u8)> {
    (prop_oneof![6 => Just(0u8), 1 => 1u8..9], any::<usize>(), any::<u8>())
}

pub fn edit_text(text: &str, (kind, at, byte): (u8, usize, u8)) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    let at = if b.is_empty() { 0 } else { at % b.len() };
    match kind {
        1 => b.truncate(at),
        2 => b.insert(at, byte),
        3 if !b.is_empty() => b[at] = byte,
        4 => b.splice(0..0, [0xEF, 0xBB, 0xBF]).for_each(drop),
        5 => b.splice(0..0, [0xFF, 0xFE]).for_each(drop),
        6 => {
            let depth = 100 + byte as usize * 4;
            b = ["[".repeat(depth).into_bytes(), b, "]".repeat(depth).into_bytes()].concat();
        }
        7 => {
            if let Some(p) = text.find(|c: char| c.is_ascii_digit()) {
                b.splice(p..p, *b"1e400").for_each(drop);
            }
        }
        8 => {
            if let Some(p) = text.rfind('}') {
                b.insert(p, b',');
            }
        }
        _ => {}
    }
    b
}
