//! Deserialisation of the internally tagged config enums (`{"type": "circle", …}`:
//! [`crate::reference::Reference`], [`crate::disturbance::Disturbance`],
//! [`crate::observer::ObserverConfig`], [`crate::control::ControllerConfig`]).
//!
//! Why not `#[derive(Deserialize)]` with `#[serde(tag = "type")]`: serde buffers the object in
//! its private `Content` and compiles every payload type's `Deserialize` once more for that
//! buffer, while [`crate::config::refine`] compiles each payload type for a
//! [`serde_json::Value`] as well (to recover the path inside the payload). Here the object is
//! buffered as a `Value` and the payload goes through one instantiation,
//! [`deserialize_value`] (`serde_path_to_error` over `&Value`, as `config::from_value` reads
//! the rest of a scenario), which `refine` calls too: one copy of each payload's code in the
//! wasm module instead of two.
//!
//! The outer behaviour is serde's: the same `expecting` text ("internally tagged enum …"),
//! `missing field `type``, `duplicate field `type``, `unknown variant …` reported at
//! `….type` (the tag is read while the object is walked, as serde does), a sequence form whose
//! first element is the tag, and a payload error reported at the enum's path (which
//! `refine` then resolves to the field inside).
//!
//! The payload is buffered as a `Value`, whose deserialiser differs from serde's `Content` in
//! three corners, each emulated so that every outcome and message stays serde's:
//! - `Content` keeps duplicate keys and reports the first problem in document order: a bad
//!   value at a key's first occurrence, else `duplicate field` at its second. A `Value` keeps
//!   the last occurrence; duplicates are recorded while buffering and replayed in document
//!   order once the deduplicated payload is valid ([`replay_duplicates`]).
//! - a list longer than its type takes: `Value` says "expected fewer elements in array",
//!   `Content` "expected N elements in sequence" ([`content_message`]).
//! - `Content` takes `{}` where a unit is expected (`"wave": {"sin": {}}`); it is buffered as
//!   null (see [`Collect`]).
//!
//! In the object form a payload error's message is replaced by `config::refine`'s anyway (it
//! deserialises the same `Value`). Left as a `Value` has it, in input that no documentation
//! shows and that is refused before and after (only which of its problems the message names
//! may differ): a payload given as a sequence (`["sinusoids", 1.5, …]`, a form serde accepts)
//! whose nested objects hold a duplicate key, two errors, or `{}` beside an error; a duplicate
//! key inside a one-key enum object (`{"sin": null, "sin": null}`); an object that a later
//! duplicate key replaces, holding a duplicate key or two errors of its own. A differential
//! run of 109 405 generated configurations against serde's derive (every tagged enum, object
//! and sequence forms, duplicates, wrong types, missing and unknown keys) found those 35 and no
//! other difference, and no difference in what is accepted.

use serde::de::{self, DeserializeOwned, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::fmt;
use std::marker::PhantomData;

/// The tag's key.
const TAG: &str = "type";

/// Reads an internally tagged object (or sequence): its tag as `Tag` (a
/// `#[serde(variant_identifier)]` enum) and the rest as a payload for [`payload`].
pub(crate) fn read<'de, D, Tag>(d: D, expecting: &'static str) -> Result<(Tag, Buffered), D::Error>
where
    D: Deserializer<'de>,
    Tag: de::Deserialize<'de>,
{
    d.deserialize_any(TaggedVisitor { expecting, tag: PhantomData })
}

/// The payload of a tagged object (duplicate keys dropped, the last occurrence kept) and the
/// duplicates met while buffering it.
pub(crate) struct Buffered {
    value: Value,
    seen: Seen,
}

/// A step into a payload: an object's key or a list's index.
#[derive(Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

/// A key given twice in one object of the payload.
struct Duplicate {
    /// The object's place in the payload.
    at: Vec<Seg>,
    key: String,
    /// Document-order positions of the key's first and second occurrence.
    first: usize,
    second: usize,
    /// The value at the first occurrence (the payload holds the last).
    value: Value,
}

/// What [`Collect`] keeps while buffering: where it is and the duplicates so far.
#[derive(Default)]
struct Seen {
    at: Vec<Seg>,
    /// Entries read so far, in document order (the next entry's position).
    entries: usize,
    duplicates: Vec<Duplicate>,
}

/// The state of one object being buffered: each key's first position and value count.
#[derive(Default)]
struct Keys(Vec<(String, usize, u32)>);

impl Seen {
    /// Notes key `key` of the current object, before its value is read.
    fn key(&mut self, keys: &mut Keys, key: &str, obj: &Map<String, Value>) {
        let pos = self.entries;
        self.entries += 1;
        match keys.0.iter_mut().find(|(k, ..)| k == key) {
            None => keys.0.push((key.to_owned(), pos, 1)),
            Some((_, first, count)) => {
                *count += 1;
                if *count == 2 {
                    // A third occurrence changes nothing: serde stops at the second.
                    self.duplicates.push(Duplicate {
                        at: self.at.clone(),
                        key: key.to_owned(),
                        first: *first,
                        second: pos,
                        value: obj[key].clone(),
                    });
                }
            }
        }
    }
}

/// An error from [`deserialize_value`].
pub(crate) type PathError = serde_path_to_error::Error<serde_json::Error>;

/// `T` from a `Value`, tracking the path: the one instantiation per payload type that both
/// this module and `config::refine` call. Never inlined, so that it stays one copy. Borrowed,
/// as `config::from_value` reads a whole scenario: the path-tracking code for the fields
/// (`f64`, `[f64; 3]`, …) is then shared with the rest of the scenario. (serde_json's owned and
/// borrowed `Value` deserialisers word every error alike.)
#[inline(never)]
pub(crate) fn deserialize_value<T: DeserializeOwned>(v: &Value) -> Result<T, PathError> {
    serde_path_to_error::deserialize(v)
}

/// Whether `T` takes a value, and its error: what the emulation below probes with, so that
/// the emulation itself is compiled once, not per payload type.
type Probe = fn(&Value) -> Result<(), PathError>;

fn probe<T: DeserializeOwned>(v: &Value) -> Result<(), PathError> {
    deserialize_value::<T>(v).map(drop)
}

/// Deserialises a payload `T` from what [`read`] buffered; an error is reported with serde's
/// message, at the enum (the caller's path).
pub(crate) fn payload<T: DeserializeOwned, E: de::Error>(b: Buffered) -> Result<T, E> {
    let value = check(b, probe::<T>).map_err(E::custom)?;
    // Checked just now; deserialising twice keeps the per-type code to these two calls.
    deserialize_value::<T>(&value).map_err(|e| E::custom(e.into_inner()))
}

/// The payload if `T` (behind `probe`) takes it, else the message serde's `Content` gives.
fn check(b: Buffered, probe: Probe) -> Result<Value, String> {
    match probe(&b.value) {
        Ok(()) if b.seen.duplicates.is_empty() => Ok(b.value),
        Ok(()) => Err(replay_duplicates(b.value, b.seen.duplicates, probe)),
        Err(e) => Err(content_message(b.value, e, probe)),
    }
}

/// Whether `T` takes `value`, with `Content`'s message if not.
fn attempt(value: Value, probe: Probe) -> Result<(), String> {
    match probe(&value) {
        Ok(()) => Ok(()),
        Err(e) => Err(content_message(value, e, probe)),
    }
}

const FEWER: &str = ", expected fewer elements in array";

/// The message of `e` (from deserialising `value`) as `Content` gives it. A list longer than
/// its type takes is "invalid length N, expected fewer elements in array" from a `Value` but
/// "invalid length N, expected K elements in sequence" from `Content`, where K is how many
/// elements the type read: found by cutting the list until that error goes.
fn content_message(value: Value, e: PathError, probe: Probe) -> String {
    let message = e.inner().to_string();
    let Some(n) = message.strip_prefix("invalid length ").and_then(|m| m.strip_suffix(FEWER)) else {
        return message;
    };
    let at: Vec<Seg> = e
        .path()
        .iter()
        .filter_map(|s| match s {
            serde_path_to_error::Segment::Seq { index } => Some(Seg::Index(*index)),
            serde_path_to_error::Segment::Map { key } => Some(Seg::Key(key.clone())),
            _ => None,
        })
        .collect();
    let Ok(n) = n.parse::<usize>() else { return message };
    let path = e.path().to_string();
    let same = |k: usize, e: &PathError| {
        e.path().to_string() == path && e.inner().to_string() == format!("invalid length {k}{FEWER}")
    };
    for k in (0..n).rev() {
        let mut cut = value.clone();
        match place(&mut cut, &at) {
            Some(Value::Array(list)) => list.truncate(k),
            _ => return message,
        }
        match probe(&cut) {
            Err(e) if same(k, &e) => continue,
            _ => {
                let what = if k == 1 { "1 element".to_string() } else { format!("{k} elements") };
                return format!("invalid length {n}, expected {what} in sequence");
            }
        }
    }
    message
}

/// The value at `at` in `v`.
fn place<'v>(v: &'v mut Value, at: &[Seg]) -> Option<&'v mut Value> {
    at.iter().try_fold(v, |v, seg| match seg {
        Seg::Key(k) => v.get_mut(k.as_str()),
        Seg::Index(i) => v.get_mut(*i),
    })
}

/// The first problem serde's `Content` meets in a payload with duplicate keys whose
/// deduplicated form (`value`) is valid: walking the duplicates in document order, the value at
/// a key's first occurrence (put back in place of the last, and kept there: what follows it in
/// the document lies inside it or after it) if `T` refuses it, else `duplicate field` at the
/// key's second occurrence.
fn replay_duplicates(mut value: Value, duplicates: Vec<Duplicate>, probe: Probe) -> String {
    enum Step {
        First(Vec<Seg>, String, Value),
        Second(String),
    }
    let mut steps: Vec<(usize, Step)> = Vec::new();
    for d in duplicates {
        steps.push((d.first, Step::First(d.at, d.key.clone(), d.value)));
        steps.push((d.second, Step::Second(d.key)));
    }
    steps.sort_by_key(|(pos, _)| *pos);
    for (_, step) in steps {
        match step {
            Step::Second(key) => return format!("duplicate field `{key}`"),
            Step::First(at, key, first) => {
                let Some(slot) = place(&mut value, &at).and_then(|o| o.get_mut(key.as_str())) else {
                    // Inside a value a later duplicate replaced: not in the payload any more.
                    continue;
                };
                *slot = first;
                if let Err(message) = attempt(value.clone(), probe) {
                    return message;
                }
            }
        }
    }
    unreachable!("every duplicate has a second occurrence")
}

struct TaggedVisitor<Tag> {
    expecting: &'static str,
    tag: PhantomData<Tag>,
}

impl<'de, Tag: de::Deserialize<'de>> Visitor<'de> for TaggedVisitor<Tag> {
    type Value = (Tag, Buffered);

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.expecting)
    }

    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<Self::Value, S::Error> {
        let tag = match seq.next_element()? {
            Some(tag) => tag,
            None => return Err(de::Error::missing_field(TAG)),
        };
        let mut seen = Seen::default();
        let mut rest = Vec::new();
        loop {
            seen.at.push(Seg::Index(rest.len()));
            let v = seq.next_element_seed(Collect { seen: &mut seen })?;
            seen.at.pop();
            match v {
                Some(v) => rest.push(v),
                None => break,
            }
        }
        Ok((tag, Buffered { value: Value::Array(rest), seen }))
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Self::Value, M::Error> {
        let mut tag = None;
        let mut seen = Seen::default();
        let mut keys = Keys::default();
        let mut obj = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if key == TAG {
                if tag.is_some() {
                    return Err(de::Error::duplicate_field(TAG));
                }
                tag = Some(map.next_value()?);
            } else {
                let v = collect_entry(&mut map, &mut seen, &mut keys, &obj, &key)?;
                obj.insert(key, v);
            }
        }
        match tag {
            None => Err(de::Error::missing_field(TAG)),
            Some(tag) => Ok((tag, Buffered { value: Value::Object(obj), seen })),
        }
    }
}

/// Reads the value of `key` (just read from `map`) into a `Value`, noting duplicates.
fn collect_entry<'de, M: MapAccess<'de>>(
    map: &mut M,
    seen: &mut Seen,
    keys: &mut Keys,
    obj: &Map<String, Value>,
    key: &str,
) -> Result<Value, M::Error> {
    seen.key(keys, key, obj);
    seen.at.push(Seg::Key(key.to_owned()));
    let v = map.next_value_seed(Collect { seen: &mut *seen });
    seen.at.pop();
    v
}

/// Buffers any JSON value as a `Value` (as `Value`'s own visitor does), noting duplicate keys.
struct Collect<'a> {
    seen: &'a mut Seen,
}

impl<'de> DeserializeSeed<'de> for Collect<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Collect<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any valid JSON value")
    }
    fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
        Ok(Value::Bool(b))
    }
    fn visit_i64<E>(self, i: i64) -> Result<Value, E> {
        Ok(Value::from(i))
    }
    fn visit_u64<E>(self, u: u64) -> Result<Value, E> {
        Ok(Value::from(u))
    }
    fn visit_f64<E>(self, f: f64) -> Result<Value, E> {
        // As `Value`'s own visitor: a non-finite number (not from JSON) becomes null.
        Ok(serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, s: &str) -> Result<Value, E> {
        Ok(Value::String(s.to_owned()))
    }
    fn visit_string<E>(self, s: String) -> Result<Value, E> {
        Ok(Value::String(s))
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<Value, S::Error> {
        let mut v = Vec::new();
        loop {
            self.seen.at.push(Seg::Index(v.len()));
            let x = seq.next_element_seed(Collect { seen: &mut *self.seen });
            self.seen.at.pop();
            match x? {
                Some(x) => v.push(x),
                None => return Ok(Value::Array(v)),
            }
        }
    }
    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Value, M::Error> {
        let mut keys = Keys::default();
        let mut obj = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let v = collect_entry(&mut map, self.seen, &mut keys, &obj, &key)?;
            obj.insert(key, v);
        }
        // `Content` takes `{}` for a unit, so `{"sin": {}}` is the variant `sin`; a `Value`
        // takes only null. No payload field takes null (nor a unit) otherwise, so this changes
        // no other outcome.
        if obj.len() == 1 {
            if let Some(v) = obj.values_mut().next().filter(|v| v.as_object().is_some_and(Map::is_empty)) {
                *v = Value::Null;
            }
        }
        Ok(Value::Object(obj))
    }
}

/// The payload of a variant without fields (`{"type": "zero"}`): any other key is an unknown
/// field, as for serde's `Zero {}` under `deny_unknown_fields`.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NoFields {}
