// Messages between the page and the sweep workers. One script plays two roles: pool workers
// run the grid points they are handed, one at a time; the "planner" (a single long-lived
// worker) validates the settings as they are typed and answers `scenario(i)` for a click.
import type { Scenario, SweepRow, SweepSpec } from '../../pkg/rov_sim.js';

/** What the core says about a spec it accepted. */
export interface SweepInfo {
  size: number;
  axisValues: number[][];
  columns: string[];
  header: string;
}

export type ToSweepWorker =
  /** The compiled wasm core (first message). */
  | { type: 'core'; module: WebAssembly.Module }
  /** Pool: construct the `Sweep` (each worker its own), then wait for `run`. */
  | { type: 'init'; spec: SweepSpec }
  | { type: 'run'; index: number }
  /** Planner: check a spec; only the newest request waiting is answered. */
  | { type: 'validate'; seq: number; spec: SweepSpec }
  | { type: 'scenario'; seq: number; spec: SweepSpec; index: number };

export type FromSweepWorker =
  | { type: 'booted' }
  | ({ type: 'ready' } & SweepInfo)
  | { type: 'invalid'; message: string }
  | { type: 'point'; index: number; rows: SweepRow[]; csv: string; ms: number }
  | ({ type: 'validated'; seq: number; ok: true } & SweepInfo)
  | { type: 'validated'; seq: number; ok: false; message: string }
  | { type: 'scenario'; seq: number; ok: true; scenario: Scenario }
  | { type: 'scenario'; seq: number; ok: false; message: string }
  | { type: 'error'; message: string };
