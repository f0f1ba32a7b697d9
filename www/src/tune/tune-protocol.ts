// Messages between the page's coordinator (one `Tuner` on the main thread: ask/tell) and the
// tune workers (each its own `Tuner` from the same spec, evaluating the jobs it is sent). A
// job's result is the core's JSON text, passed to `tell` unchanged, so the study's files are
// the same bytes whichever worker ran which job, in whatever order (tests/node/tune.test.mjs).
import type { TuneJob } from '../../pkg-tune/rov_sim_tune.js';

export type ToTuneWorker =
  /** The compiled tuning module (first message). */
  | { type: 'core'; module: WebAssembly.Module }
  /** Build this worker's `Tuner` from the study's spec. */
  | { type: 'init'; spec: unknown }
  | { type: 'job'; job: TuneJob };

export type FromTuneWorker =
  | { type: 'ready' }
  | { type: 'invalid'; message: string }
  | { type: 'result'; id: number; text: string; ms: number }
  | { type: 'error'; message: string };
