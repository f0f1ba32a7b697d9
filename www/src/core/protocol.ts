// Messages between the page and the simulation worker. Channels travel as transferred
// Float64Arrays (copies made by the wasm API), so a finished run costs no structured clone.
import type {
  ClaimsReport, Compensation, LoopMetrics, Report, Scenario, StabilityConditions,
} from '../../pkg/rov_sim.js';

/** Eq 26 for one loop: the core's answer, its error for malformed gains, or null (no proposed controller). */
export type StabilityEntry = StabilityConditions | { error: string } | null;

export type ToWorker =
  | { type: 'run'; gen: number; config: Scenario }
  | { type: 'claims'; case: 1 | 2; reading: Compensation };

export interface LoopData {
  id: string;
  /** Channel names in CSV column order (the core's `channelNames`). */
  names: string[];
  units: string[];
  channels: Float64Array[];
}

export interface RunResult {
  type: 'result';
  gen: number;
  /** The validated config with defaults filled in (the core's `scenario()`). */
  scenario: Scenario;
  metrics: LoopMetrics[];
  loops: LoopData[];
  /** Time spent inside the core's `step` (ms). */
  elapsedMs: number;
  /** Wall time in the worker from receiving the config to posting this (ms). */
  wallMs: number;
}

export type FromWorker =
  | { type: 'ready'; version: string; presets: Record<string, Scenario> }
  | {
      type: 'validated';
      gen: number;
      report: Report;
      /** Eq 26 per loop, in config order; null where the loop has no proposed controller. */
      stability: StabilityEntry[];
    }
  | { type: 'progress'; gen: number; t: number; tEnd: number; stepsDone: number; totalSteps: number }
  | RunResult
  | { type: 'cancelled'; gen: number }
  | { type: 'claims'; key: string; report: ClaimsReport }
  | { type: 'error'; gen: number | null; message: string };

export const claimsKey = (c: 1 | 2, reading: Compensation): string => `${c}:${reading}`;
