//! Running a sweep in bounded memory: points run on worker threads and their rows are handed
//! on in grid order as soon as they and every point before them are done, through a reorder
//! window of at most `window` points. Memory is the window's rows, whatever the grid's size
//! (the CLI streams them to its CSV); a partial output written so can be resumed
//! ([`check_partial`]).

use super::rows::{check_row, read_line, Key};
use super::{Sweep, SweepRow};
use crate::config::ConfigError;
use std::collections::BTreeMap;
use std::io::BufRead;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Condvar, Mutex};

/// The reorder window for `threads` workers: 16 points per worker, at least 64. A point's rows
/// are about 1.5 KB, so the window holds well under a megabyte.
pub fn default_window(threads: usize) -> usize {
    (16 * threads).max(64)
}

/// Runs the points `point(0)`, `point(1)`, … `point(count − 1)` of `sw` on `threads` threads
/// (1: on the calling thread, as on wasm32) and calls `sink(point, rows)` for each in that
/// order, on the calling thread. At most `window` points are running or waiting to be handed
/// on. Stops at the first error of `sink` or of a point (out of range) and returns it; the
/// points being run then finish and are dropped.
pub fn run_ordered<E: From<ConfigError>>(
    sw: &Sweep,
    point: impl Fn(usize) -> usize + Sync,
    count: usize,
    threads: usize,
    window: usize,
    mut sink: impl FnMut(usize, Vec<SweepRow>) -> Result<(), E>,
) -> Result<(), E> {
    if threads <= 1 || count <= 1 {
        for j in 0..count {
            let i = point(j);
            sink(i, sw.try_run_point(i)?)?;
        }
        return Ok(());
    }
    let window = window.max(1);
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let written = Mutex::new(0usize);
    let room = Condvar::new();
    let (tx, rx) = mpsc::channel::<(usize, Result<Vec<SweepRow>, ConfigError>)>();
    std::thread::scope(|scope| {
        for _ in 0..threads.min(count) {
            let tx = tx.clone();
            let (next, stop, written, room, point) = (&next, &stop, &written, &room, &point);
            scope.spawn(move || loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                if j >= count || stop.load(Ordering::Relaxed) {
                    break;
                }
                {
                    // Positions are claimed in order, so the worker holding the oldest
                    // unwritten one never waits here: no deadlock.
                    let mut w = written.lock().unwrap_or_else(|p| p.into_inner());
                    while j >= *w + window && !stop.load(Ordering::Relaxed) {
                        w = room.wait(w).unwrap_or_else(|p| p.into_inner());
                    }
                }
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                if tx.send((j, sw.try_run_point(point(j)))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        let mut pending: BTreeMap<usize, Result<Vec<SweepRow>, ConfigError>> = BTreeMap::new();
        let mut done = 0usize;
        let mut result = Ok(());
        'receive: for (j, rows) in rx.iter() {
            pending.insert(j, rows);
            while let Some(rows) = pending.remove(&done) {
                let step = rows.map_err(E::from).and_then(|rows| sink(point(done), rows));
                if let Err(e) = step {
                    result = Err(e);
                    break 'receive;
                }
                done += 1;
                *written.lock().unwrap_or_else(|p| p.into_inner()) = done;
                room.notify_all();
            }
        }
        if result.is_err() {
            stop.store(true, Ordering::Relaxed);
            let _guard = written.lock().unwrap_or_else(|p| p.into_inner());
            room.notify_all();
        }
        result
    })
}

/// What a partial output holds: how many points of the sequence are complete, and the bytes
/// they take (the header included); anything after is a torn tail to drop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Partial {
    pub points: usize,
    pub bytes: u64,
}

/// Checks a partial output of `sw` whose points are `point(0)`, `point(1)`, … (`count` of
/// them): the header, then complete points in that order, every row exactly as the sweep
/// writes it for that point and loop. A torn last line or an unfinished last point is not an
/// error (that is what a kill leaves): it is dropped. Anything else — another header, a row of
/// another point or loop, a wrong axis value — means the file is not a partial of this sweep,
/// and the message says where.
pub fn check_partial(
    sw: &Sweep,
    point: impl Fn(usize) -> usize,
    count: usize,
    mut r: impl BufRead,
) -> Result<Partial, String> {
    let header = sw.csv_header();
    let mut at = Partial { points: 0, bytes: 0 };
    let Some(first) = read_line(&mut r).map_err(|m| format!("line 1: {m}"))? else { return Ok(at) };
    if !first.complete {
        if header.starts_with(&first.text) {
            return Ok(at);
        }
        return Err("line 1: not this sweep's header".into());
    }
    if first.text != header {
        return Err(format!(
            "line 1: the header differs from this sweep's:\n  got      {}\n  expected {header}",
            first.text
        ));
    }
    let mut bytes = first.bytes;
    at.bytes = bytes;
    let n_loops = sw.loop_ids().len();
    let mut line_no = 1;
    let mut loop_pos = 0;
    while let Some(line) = read_line(&mut r).map_err(|m| format!("line {}: {m}", line_no + 1))? {
        line_no += 1;
        if !line.complete {
            break;
        }
        if at.points >= count {
            return Err(format!("line {line_no}: more rows than this sweep (or shard) has"));
        }
        let want = Key { index: point(at.points), loop_pos };
        match check_row(sw, &line.text) {
            Ok(k) if k == want => {}
            Ok(k) => {
                return Err(format!(
                    "line {line_no}: point {}, loop {} where this sweep (or shard) has point {}, loop {}",
                    k.index,
                    sw.loop_ids()[k.loop_pos],
                    want.index,
                    sw.loop_ids()[want.loop_pos]
                ))
            }
            Err(m) => return Err(format!("line {line_no}: {m}")),
        }
        bytes += line.bytes;
        loop_pos += 1;
        if loop_pos == n_loops {
            loop_pos = 0;
            at = Partial { points: at.points + 1, bytes };
        }
    }
    Ok(at)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Scenario;
    use crate::sweep::{Axis, AxisValues, SweepSpec};

    fn sweep(n: usize) -> Sweep {
        sweep_by(n, 0.01)
    }

    fn sweep_by(n: usize, step: f64) -> Sweep {
        let mut base = Scenario::paper_case(1);
        base.integrator.dt = 0.01;
        base.integrator.t_end = 0.05;
        base.loops.truncate(2);
        let values = (0..n).map(|i| i as f64 * step).collect();
        let spec = SweepSpec {
            base,
            axes: vec![Axis { path: "plant.model_error".into(), values: AxisValues::List(values) }],
            loops: None,
            metrics: Some(vec!["iae".into()]),
        };
        Sweep::new(spec).unwrap()
    }

    #[test]
    fn ordered_on_threads_equals_sequential_with_a_small_window() {
        let sw = sweep(40);
        let seq: Vec<SweepRow> = (0..20).flat_map(|j| sw.run_point(2 * j + 1)).collect();
        for (threads, window) in [(1, 1), (2, 1), (3, 2), (4, 64)] {
            let mut got = Vec::new();
            let mut order = Vec::new();
            run_ordered::<ConfigError>(
                &sw,
                |j| 2 * j + 1,
                20,
                threads,
                window,
                |i, rows| {
                    order.push(i);
                    got.extend(rows);
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(order, (0..20).map(|j| 2 * j + 1).collect::<Vec<_>>(), "{threads} threads");
            assert_eq!(got, seq, "{threads} threads, window {window}");
        }
    }

    #[test]
    fn a_sink_error_stops_the_run() {
        let sw = sweep(40);
        let mut seen = 0;
        let r = run_ordered(
            &sw,
            |j| j,
            40,
            2,
            4,
            |_, _| {
                seen += 1;
                if seen == 3 {
                    Err(ConfigError { path: "sink".into(), message: "full".into() })
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!(r.unwrap_err().path, "sink");
        assert_eq!(seen, 3);
        let r = run_ordered::<ConfigError>(&sw, |j| j + 39, 2, 2, 4, |_, _| Ok(()));
        assert!(r.unwrap_err().message.contains("point index 40 out of range"));
    }

    #[test]
    fn partials_keep_whole_points_and_refuse_other_sweeps() {
        let sw = sweep(6);
        let mut text = sw.csv_header() + "\n";
        for i in [0, 2, 4] {
            for r in sw.run_point(i) {
                text += &(sw.csv_line(&r) + "\n");
            }
        }
        let full = check_partial(&sw, |j| 2 * j, 3, text.as_bytes()).unwrap();
        assert_eq!(full, Partial { points: 3, bytes: text.len() as u64 });
        // A kill mid-line, or between the loops of a point, drops the unfinished point.
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        let cut = lines[..6].concat() + &lines[6][..5];
        let p = check_partial(&sw, |j| 2 * j, 3, cut.as_bytes()).unwrap();
        assert_eq!(p, Partial { points: 2, bytes: lines[..5].concat().len() as u64 });
        let p = check_partial(&sw, |j| 2 * j, 3, lines[..4].concat().as_bytes()).unwrap();
        assert_eq!(p.points, 1);
        assert_eq!(check_partial(&sw, |j| 2 * j, 3, &b"ind"[..]).unwrap(), Partial { points: 0, bytes: 0 });
        // Another shard's points, or another sweep's values, are refused.
        let e = check_partial(&sw, |j| 2 * j + 1, 3, text.as_bytes()).unwrap_err();
        assert!(e.starts_with("line 2: point 0, loop proposed_ftdo where this sweep (or shard) has point 1"), "{e}");
        let e = check_partial(&sweep_by(6, 0.02), |j| 2 * j, 3, text.as_bytes()).unwrap_err();
        assert!(e.starts_with("line 4: plant.model_error = 0.02 at point 2, but this sweep has 0.04"), "{e}");
        let e = check_partial(&sw, |j| 2 * j, 2, text.as_bytes()).unwrap_err();
        assert!(e.contains("more rows than"), "{e}");
    }
}
