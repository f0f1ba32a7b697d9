// A map with N seeds per cell (issue #24): each cell is N points of the sweep (its last axis is
// `seed`), summarised as `rov-sim summary` does (src/sweep/summary.rs): the share of runs that
// finished with every largest steady-state |e| within the band, and the 5th percentile, median
// and 95th percentile of each metric over the runs that finished (type 7, as numpy's default).
// The rows are the core's; only these counts and order statistics are taken here, with the
// same floating-point operations, and the summary's CSV is written in the core's number form,
// so it equals the CLI's byte for byte (tests/browser/robustness-mc.test.mjs).
import type { SweepRow } from '../../pkg/rov_sim.js';
import type { MapRun } from './maps';

/** Success band of the largest steady-state |e| in x, y, ψ (m, m, rad). */
export type Band = [number, number, number];

/** The `p`-quantile of ascending `x` (at least one value): type 7, as src/sweep/summary.rs. */
export function quantile(x: number[], p: number): number {
  const h = (x.length - 1) * p;
  const lo = Math.floor(h);
  const hi = Math.min(lo + 1, x.length - 1);
  return x[lo] + (h - lo) * (x[hi] - x[lo]);
}

/**
 * `x` as the core writes it (Rust's ryu crate): the shortest digits that read back to the same
 * double, plainly for 1e-5 ≤ |x| < 1e16 (whole numbers with ".0"), otherwise as d.ddde±n.
 */
export function csvNumber(x: number): string {
  if (x === 0) return Object.is(x, -0) ? '-0.0' : '0.0';
  const [m, e] = x.toExponential().split('e');
  const sign = x < 0 ? '-' : '';
  const d = m.replace(/[-.]/g, '');
  const kk = Number(e) + 1; // the decimal point's place: x = 0.d × 10^kk
  if (kk >= d.length && kk <= 16) return `${sign}${d}${'0'.repeat(kk - d.length)}.0`;
  if (kk > 0 && kk <= 16) return `${sign}${d.slice(0, kk)}.${d.slice(kk)}`;
  if (kk > -5 && kk <= 0) return `${sign}0.${'0'.repeat(-kk)}${d}`;
  return `${sign}${d[0]}${d.length > 1 ? `.${d.slice(1)}` : ''}e${kk - 1}`;
}

export interface CellRuns {
  runs: number;
  /** The rows of the runs that finished. */
  finished: SweepRow[];
  /** How many of all runs finished within the band. */
  within: number;
}

/** Cell `c`'s runs of loop `id`, or null while one of them is still to come. */
export function cellRuns(run: MapRun, c: number, id: string, band: Band): CellRuns | null {
  const n = run.seeds;
  const cols = run.info?.columns ?? [];
  const err = ['x', 'y', 'psi'].map((d) => cols.indexOf(`max_abs_error_ss_${d}`));
  const finished: SweepRow[] = [];
  let within = 0;
  for (let i = c * n; i < (c + 1) * n; i++) {
    const r = run.rows[i]?.find((x) => x.loop_id === id);
    if (!r) return null;
    if (r.status.state !== 'finished') continue;
    finished.push(r);
    if (err.every((k, d) => typeof r.metrics[k] === 'number' && (r.metrics[k] as number) <= band[d])) within++;
  }
  return { runs: n, finished, within };
}

/** Column `k`'s values over the runs that finished, ascending. */
export const sortedValues = (finished: SweepRow[], k: number): number[] =>
  finished
    .map((r) => r.metrics[k])
    .filter((v): v is number => typeof v === 'number')
    // Ascending as Rust's total order (−0 before 0), so even a zero's sign is the CLI's.
    .sort((a, b) => a - b || Number(Object.is(b, -0)) - Number(Object.is(a, -0)));

/** What a cell shows: the share within the band in %, or column `k`'s median; null when it has none. */
export function cellStat(cr: CellRuns, k: number, share: boolean): number | null {
  if (share) return (100 * cr.within) / cr.runs;
  const v = sortedValues(cr.finished, k);
  return v.length ? quantile(v, 0.5) : null;
}

/** The summary over the seeds, as `rov-sim summary --band x,y,ψ` writes it for this map. */
export function summaryCsv(run: MapRun, band: Band): string {
  const info = run.info;
  if (!info) return '';
  const n = run.seeds;
  const head = [...run.spec.axes.slice(0, -1).map((a) => a.path), 'loop', 'runs', 'diverged', 'within_band'];
  for (const c of info.columns) head.push(`${c}_p5`, `${c}_median`, `${c}_p95`);
  const lines = [head.join(',')];
  for (let c = 0; c < info.size / n; c++) {
    // The map's own axes at the cell (row-major, the first slowest; the seed axis is last).
    const axes = info.axisValues.slice(0, -1);
    const at: string[] = [];
    for (let k = axes.length - 1, rest = c; k >= 0; k--) {
      at[k] = csvNumber(axes[k][rest % axes[k].length]);
      rest = Math.floor(rest / axes[k].length);
    }
    for (const id of run.loops) {
      const cr = cellRuns(run, c, id, band);
      if (!cr) return '';
      const line = [...at, id, n, n - cr.finished.length, csvNumber(cr.within / n)];
      info.columns.forEach((_, k) => {
        const v = sortedValues(cr.finished, k);
        for (const p of [0.05, 0.5, 0.95]) line.push(v.length ? csvNumber(quantile(v, p)) : '');
      });
      lines.push(line.join(','));
    }
  }
  return `${lines.join('\n')}\n`;
}
