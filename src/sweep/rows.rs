//! Reading a sweep's CSV back strictly: a row is accepted only if it is exactly what
//! [`Sweep::csv_line`] writes for some point and loop of this sweep, so a file that passes
//! these checks merges (or resumes) to the same bytes as an unsharded run.

use super::Sweep;
use std::io::{self, BufRead};

/// Longest line accepted: far above a real row (index, two axis values, loop id, status and
/// 40 metrics at 24 characters each is under 1.2 KB), small enough that a file without
/// newlines cannot fill memory.
pub(crate) const MAX_LINE: usize = 64 * 1024;

/// A line as read: its text (without the newline) and whether it ended with one.
pub(crate) struct Line {
    pub text: String,
    pub complete: bool,
    /// Bytes taken from the file, newline included.
    pub bytes: u64,
}

/// Reads the next line of at most [`MAX_LINE`] bytes; `Ok(None)` at the end. An error is
/// already a message (too long, not UTF-8, or the I/O error).
pub(crate) fn read_line<R: BufRead>(r: &mut R) -> Result<Option<Line>, String> {
    let mut buf = Vec::new();
    let n = io::Read::take(r.by_ref(), MAX_LINE as u64 + 1)
        .read_until(b'\n', &mut buf)
        .map_err(|e: io::Error| e.to_string())?;
    if n == 0 {
        return Ok(None);
    }
    let complete = buf.last() == Some(&b'\n');
    if complete {
        buf.pop();
    } else if buf.len() > MAX_LINE {
        return Err(format!("longer than {MAX_LINE} bytes: not a row of a sweep"));
    }
    let text = String::from_utf8(buf).map_err(|e| format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))?;
    Ok(Some(Line { text, complete, bytes: n as u64 }))
}

/// Where a row belongs: grid point and position of its loop in [`Sweep::loop_ids`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Key {
    pub index: usize,
    pub loop_pos: usize,
}

fn canonical_f64(field: &str, what: &str) -> Result<(), String> {
    let x: f64 = field.parse().map_err(|_| format!("{what} {field:?} is not a number"))?;
    let mut buf = ryu::Buffer::new();
    if buf.format(x) != field {
        return Err(format!("{what} {field:?} is not in the form rov-sim writes ({:?})", buf.format(x)));
    }
    Ok(())
}

/// Checks `line` as a row of `sw`: exact column count, a canonical index in range (parsed as
/// `u64` and compared before anything is allocated), the axis values of that point, a loop
/// of the sweep, a status with its `diverged_at`, and metric fields empty or numbers in the
/// form rov-sim writes. Returns where the row belongs.
pub(crate) fn check_row(sw: &Sweep, line: &str) -> Result<Key, String> {
    let n_axes = sw.axes.len();
    let want = 1 + n_axes + 3 + sw.metric_columns().len();
    let fields: Vec<&str> = line.splitn(want + 1, ',').collect();
    if fields.len() != want {
        let got = if fields.len() > want { "more".to_string() } else { fields.len().to_string() };
        return Err(format!("has {got} columns; this sweep's rows have {want}"));
    }
    let index: u64 = fields[0].parse().map_err(|_| format!("grid index {:?} is not a whole number", fields[0]))?;
    if index >= sw.len() as u64 {
        return Err(format!("grid index {index} is beyond the {} points of the sweep", sw.len()));
    }
    if fields[0] != index.to_string() {
        return Err(format!("grid index {:?} is not in the form rov-sim writes", fields[0]));
    }
    let index = index as usize;
    let mut buf = ryu::Buffer::new();
    for (k, (field, value)) in fields[1..=n_axes].iter().zip(sw.point(index)).enumerate() {
        let expected = buf.format(value);
        if *field != expected {
            return Err(format!(
                "{} = {field} at point {index}, but this sweep has {expected} there: a shard of another sweep?",
                sw.spec().axes[k].path
            ));
        }
    }
    let id = fields[n_axes + 1];
    let loop_pos = sw
        .loop_ids()
        .iter()
        .position(|l| l == id)
        .ok_or_else(|| format!("loop {id:?} is not one of this sweep's ({})", sw.loop_ids().join(", ")))?;
    match (fields[n_axes + 2], fields[n_axes + 3]) {
        ("finished" | "running", "") => {}
        ("diverged", t) => canonical_f64(t, "diverged_at")?,
        ("finished" | "running", t) => return Err(format!("diverged_at {t:?} on a row that did not diverge")),
        (s, _) => return Err(format!("status {s:?} is not finished, diverged or running")),
    }
    for (name, field) in sw.metric_columns().iter().zip(&fields[n_axes + 4..]) {
        if !field.is_empty() {
            canonical_f64(field, name)?;
        }
    }
    Ok(Key { index, loop_pos })
}
