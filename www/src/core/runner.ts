// The page's side of the worker: numbers each run request, drops answers to superseded ones,
// and caches the claims per case + reading (they depend on nothing else).
import type { ClaimsReport, Compensation, Scenario } from '../../pkg/rov_sim.js';
import { claimsKey, type FromWorker, type RunResult, type ToWorker } from './protocol';

export interface RunnerEvents {
  ready(version: string, presets: Record<string, Scenario>): void;
  validated(msg: FromWorker & { type: 'validated' }): void;
  progress(msg: FromWorker & { type: 'progress' }): void;
  result(msg: RunResult): void;
  claims(key: string, report: ClaimsReport): void;
  error(message: string, forRun: boolean): void;
}

export class Runner {
  private worker: Worker;
  private gen = 0;
  private claimsCache = new Map<string, ClaimsReport>();
  private claimsAsked = new Set<string>();

  constructor(private on: RunnerEvents) {
    this.worker = new Worker(new URL('./sim-worker.ts', import.meta.url), { type: 'module', name: 'rov-sim core' });
    this.worker.onmessage = (e: MessageEvent<FromWorker>) => this.receive(e.data);
    this.worker.onerror = (e) => this.on.error(`the simulation worker failed: ${e.message || 'unknown error'}`, true);
  }

  get current(): number {
    return this.gen;
  }

  /** Starts a run; the one in flight (if any) stops at its next chunk. Returns its number. */
  run(config: Scenario): number {
    this.gen += 1;
    this.post({ type: 'run', gen: this.gen, config });
    return this.gen;
  }

  claims(c: 1 | 2, reading: Compensation): ClaimsReport | null {
    const key = claimsKey(c, reading);
    const hit = this.claimsCache.get(key);
    if (hit) return hit;
    if (!this.claimsAsked.has(key)) {
      this.claimsAsked.add(key);
      this.post({ type: 'claims', case: c, reading });
    }
    return null;
  }

  private post(m: ToWorker): void {
    this.worker.postMessage(m);
  }

  private receive(m: FromWorker): void {
    switch (m.type) {
      case 'ready':
        this.on.ready(m.version, m.presets);
        break;
      case 'validated':
        if (m.gen === this.gen) this.on.validated(m);
        break;
      case 'progress':
        if (m.gen === this.gen) this.on.progress(m);
        break;
      case 'result':
        if (m.gen === this.gen) this.on.result(m);
        break;
      case 'cancelled':
        break;
      case 'claims':
        this.claimsCache.set(m.key, m.report);
        this.on.claims(m.key, m.report);
        break;
      case 'error':
        if (m.gen === null || m.gen === this.gen) this.on.error(m.message, m.gen !== null);
        break;
    }
  }
}
