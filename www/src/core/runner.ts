// The page's side of the simulation workers: a pool of one worker per core (at most one per
// loop of the run). Each run gets a number; its loops are split over the workers so that
// their step costs balance, the chunks they stream are assembled into full-length channel
// buffers per loop (`LiveRun`), and answers to superseded runs are dropped. A newer run (or
// `cancel`) stops every worker's older work at its next chunk. One more worker, beside the
// runs, reports on each committed config (every error and warning, eq 26) and computes the
// claims (both paper cases, ~0.5 s in one call), cached per case + reading.
import type { ClaimsReport, Compensation, LoopConfig, Scenario } from '../../pkg/rov_sim.js';
import { claimsKey, type Chunk, type FromWorker, type GroupDone, type LoopData, type RunResult, type ToWorker } from './protocol';
import { LiveRun } from './live-run';
import { spawnSimWorker } from './spawn';
import { coreModule } from './wasm-module';

export { LiveRun };

export interface RunnerEvents {
  ready(version: string, presets: Record<string, Scenario>): void;
  validated(msg: FromWorker & { type: 'validated' }): void;
  /** New samples of loop `index` of the run in flight. */
  chunk(run: LiveRun, index: number): void;
  result(msg: RunResult): void;
  claims(key: string, report: ClaimsReport): void;
  /** `forRun`: the run in flight failed; otherwise the core or a worker could not start. */
  error(message: string, forRun: boolean): void;
}

/** Workers for runs: one per core, at most `MAX_WORKERS` (a run has at most 8 loops). */
const MAX_WORKERS = 8;
export const coresAvailable = (): number => Math.max(1, Math.min(MAX_WORKERS, Math.floor(navigator.hardwareConcurrency || 1)));

/** Relative cost of a loop's RK4 step (benchmarks: the FTDO loop takes about twice the others). */
const cost = (l: LoopConfig): number => (l?.observer?.type === 'ftdo' ? 2 : 1);

/** Splits loop indices into at most `n` groups of similar total cost (longest first). */
export function partition(loops: LoopConfig[], n: number): number[][] {
  const k = Math.max(1, Math.min(n, loops.length));
  const groups: { cost: number; loops: number[] }[] = Array.from({ length: k }, () => ({ cost: 0, loops: [] }));
  const order = loops.map((l, i) => ({ i, c: cost(l) })).sort((a, b) => b.c - a.c || a.i - b.i);
  for (const { i, c } of order) {
    const g = groups.reduce((best, x) => (x.cost < best.cost ? x : best), groups[0]);
    g.cost += c;
    g.loops.push(i);
  }
  return groups.map((g) => g.loops.sort((a, b) => a - b));
}

export class Runner {
  private workers: Worker[] = [];
  /** Reports on configs (every error, warning and eq 26) and the claims: off the runs' path. */
  private service: Worker;
  private gen = 0;
  private live: LiveRun | null = null;
  private booted = false;
  private claimsCache = new Map<string, ClaimsReport>();
  private claimsAsked = new Set<string>();
  private reporting = true;
  private reportFor: { gen: number; config: Scenario } | null = null;
  /** A worker could not build its loops: said unless the report explains it. */
  private heldError: string | null = null;

  constructor(private on: RunnerEvents) {
    this.grow(Math.min(3, coresAvailable()));
    this.service = this.spawn('rov-sim reports and claims', false);
  }

  get current(): number {
    return this.gen;
  }

  /**
   * Starts a run of `config`; work in flight stops at its next chunk. Returns its number.
   * `report`: also have the whole config validated (the page's messages beside the fields,
   * eq 26): for committed edits and typing, not while a slider moves.
   */
  run(config: Scenario, report = true): number {
    this.gen += 1;
    this.live?.recycle();
    this.heldError = null;
    const loops = Array.isArray(config?.loops) ? config.loops : [];
    this.grow(Math.min(coresAvailable(), Math.max(1, loops.length)));
    const groups = partition(loops, this.workers.length);
    const used = groups.filter((g) => g.length > 0).length;
    this.live = new LiveRun(this.gen, loops.length, used, config.integrator?.t_end ?? 0);
    this.reporting = report;
    // The whole config's report comes from the service worker, beside the run, not before it:
    // at once when a core is free, else when the first worker is done with its loops (the
    // report then takes that worker's core, not a core a run needs).
    this.reportFor = report ? { gen: this.gen, config } : null;
    if (used < Math.min(coresAvailable(), this.workers.length) || used <= 1) this.sendReport();
    this.workers.forEach((w, k) => {
      const g = groups[k];
      if (g) this.post(w, { type: 'run', gen: this.gen, config, loops: g, report: false });
      else this.post(w, { type: 'cancel', gen: this.gen - 1 });
    });
    return this.gen;
  }

  /** Stops the run in flight; nothing more of it is reported. */
  cancel(): void {
    this.gen += 1;
    this.live?.recycle();
    this.live = null;
    for (const w of this.workers) this.post(w, { type: 'cancel', gen: this.gen });
  }

  /** The run in flight (null when none, or after it finished). */
  get inFlight(): LiveRun | null {
    return this.live;
  }

  claims(c: 1 | 2, reading: Compensation): ClaimsReport | null {
    const key = claimsKey(c, reading);
    const hit = this.claimsCache.get(key);
    if (hit) return hit;
    if (!this.claimsAsked.has(key)) {
      this.claimsAsked.add(key);
      this.post(this.service, { type: 'claims', case: c, reading });
    }
    return null;
  }

  private grow(n: number): void {
    while (this.workers.length < n) this.workers.push(this.spawn(`rov-sim core ${this.workers.length + 1}`, true));
  }

  private spawn(name: string, forRuns: boolean): Worker {
    const w = spawnSimWorker(name);
    coreModule().then(
      (module) => this.post(w, { type: 'core', module }),
      (e: unknown) => this.failOnce(e instanceof Error ? e.message : String(e)),
    );
    w.onmessage = (e: MessageEvent<FromWorker>) => this.receive(e.data, forRuns);
    w.onerror = (e) => {
      e.preventDefault();
      this.failOnce(`the simulation worker could not start (${e.message || 'its script did not load'})`);
    };
    return w;
  }

  private failed = false;
  /** The core cannot start (said once, however many workers hit it). */
  private failOnce(message: string): void {
    if (this.failed) return;
    this.failed = true;
    this.on.error(message, false);
  }

  private post(w: Worker, m: ToWorker): void {
    w.postMessage(m);
  }

  private receive(m: FromWorker, forRuns: boolean): void {
    switch (m.type) {
      case 'ready':
        // The first run worker's presets start the page; the others just join.
        if (forRuns && !this.booted) {
          this.booted = true;
          this.on.ready(m.version, m.presets);
        }
        break;
      case 'validated':
        if (m.gen !== this.gen) break;
        if (m.report.errors.length > 0) this.stop();
        else if (this.heldError) this.fail(this.heldError);
        this.heldError = null;
        this.on.validated(m);
        break;
      case 'chunk':
        this.chunk(m);
        break;
      case 'done':
        this.done(m);
        break;
      case 'cancelled':
        break;
      case 'claims':
        this.claimsCache.set(m.key, m.report);
        this.on.claims(m.key, m.report);
        break;
      case 'error':
        if (m.gen === null) {
          if (/could not start/.test(m.message)) this.failOnce(m.message);
          else this.on.error(m.message, false);
        }
        else if (m.gen === this.gen) {
          // Wait for the report when one is coming: it names every bad field.
          if (this.reporting) {
            this.heldError = m.message;
            this.stop();
            this.sendReport();
          } else this.fail(m.message);
        }
        break;
    }
  }

  private sendReport(): void {
    const r = this.reportFor;
    this.reportFor = null;
    if (r && r.gen === this.gen) this.post(this.service, { type: 'report', gen: r.gen, config: r.config });
  }

  /** Stops the run in flight without a new number (its report may still come). */
  private stop(): void {
    this.live?.recycle();
    this.live = null;
    for (const w of this.workers) this.post(w, { type: 'cancel', gen: this.gen });
  }

  private fail(message: string): void {
    this.stop();
    this.on.error(message, true);
  }

  private chunk(m: Chunk): void {
    const live = this.live;
    if (!live || m.gen !== live.gen) return;
    live.add(m);
    this.on.chunk(live, m.index);
  }

  private done(m: GroupDone): void {
    const live = this.live;
    if (!live || m.gen !== live.gen) return;
    this.sendReport();
    const result = live.groupDone(m);
    if (result) {
      this.live = null;
      this.on.result(result);
    }
  }
}

export type { LoopData, RunResult };
