// The host-page API over postMessage (issue #9; messages.ts declares every message). Only the
// parent window is listened to — and, with `&origin=`, only that origin, which is then the only
// one answered (otherwise replies go to '*': the metrics and the configuration are not
// secrets, and a course page on any host can read them). Anything malformed, oversized
// (> 64 KB as JSON), of an unknown type or from elsewhere is ignored with a console warning
// (at most WARNINGS of them), never thrown: a host's bug must not break the embed.
import type { ClaimsReport, Compensation, Scenario } from '../../pkg/rov_sim.js';
import type { FromWorker, RunResult } from '../core/protocol';
import type { LiveRun } from '../core/live-run';
import { claimsKey } from '../core/protocol';
import { isPlainObject } from '../shared/paths';
import { applyPatch } from '../shared/share';
import { API_VERSION, MAX_MESSAGE, type EmbedMessage, type RequestId } from './messages';

const WARNINGS = 20;
const PROGRESS_MS = 250;

/** What the API drives: the Playground and the page around it (main.ts). */
export interface ApiTarget {
  version: string;
  presets: Record<string, Scenario>;
  controls: string[];
  preset(): string;
  config(): Scenario;
  /** Replaces the configuration and runs it (forced); returns the run's number. */
  setConfig(config: Scenario): number;
  loadPreset(name: string): number;
  rerun(): number;
  latest(): RunResult | null;
  claimsFor(): [1 | 2, Compensation];
  claims(c: 1 | 2, reading: Compensation): ClaimsReport | null;
  hash(): string;
}

/** Checks `&origin=`: a serialized origin (`https://lms.example.edu`), or throws why not. */
export function checkOrigin(raw: string): string {
  let o: string;
  try {
    o = new URL(raw).origin;
  } catch {
    throw new Error(`"origin=${raw.slice(0, 60)}" is not an origin like https://lms.example.edu`);
  }
  if (o === 'null' || o !== raw.replace(/\/$/, '')) throw new Error(`"origin=${raw.slice(0, 60)}" is not an origin like https://lms.example.edu (no path)`);
  return o;
}

export class HostApi {
  private warned = 0;
  /** The request that started the run of this number. */
  private runIds = new Map<number, RequestId | undefined>();
  private progressAt = 0;
  private announced = 0;
  private claimsWaiting: { key: string; c: 1 | 2; id: RequestId | undefined }[] = [];

  constructor(private target: ApiTarget, private origin: string | null) {
    window.addEventListener('message', (e) => this.receive(e));
  }

  /** Says the embed is ready (once the Playground has booted). */
  ready(): void {
    this.post({ rovSim: 1, type: 'ready', version: this.target.version, presets: Object.keys(this.target.presets), controls: this.target.controls, hash: this.target.hash() });
  }

  // ---------------------------------------------------------------- the run's events (main.ts)

  chunk(run: LiveRun): void {
    if (run.gen !== this.announced) {
      this.announced = run.gen;
      this.progressAt = performance.now();
      this.post({ rovSim: 1, type: 'status', state: 'running', run: run.gen, ...this.idOf(run.gen) });
      return;
    }
    const now = performance.now();
    if (now - this.progressAt < PROGRESS_MS) return;
    this.progressAt = now;
    this.post({ rovSim: 1, type: 'status', state: 'progress', run: run.gen, progress: run.progress(), t: run.time(), ...this.idOf(run.gen) });
  }

  result(msg: RunResult): void {
    const id = this.idOf(msg.gen);
    this.runIds.delete(msg.gen);
    this.post(this.resultMessage(msg, id));
    const diverged = msg.metrics.filter((m) => m.status.state === 'diverged').map((m) => m.id);
    this.post({ rovSim: 1, type: 'status', state: diverged.length ? 'diverged' : 'finished', run: msg.gen, ...(diverged.length ? { diverged } : {}), ...id });
  }

  /** The core's report on a run's configuration: its errors go to the host. */
  validated(msg: FromWorker & { type: 'validated' }): void {
    const errors = msg.report.errors;
    if (errors.length === 0) return;
    const id = this.idOf(msg.gen);
    this.runIds.delete(msg.gen);
    this.post({ rovSim: 1, type: 'error', path: errors[0].path, message: errors[0].message, errors: errors.map((x) => ({ path: x.path, message: x.message })), ...id });
  }

  runFailed(gen: number, message: string): void {
    this.post({ rovSim: 1, type: 'error', path: '', message, ...this.idOf(gen) });
  }

  claims(key: string, report: ClaimsReport): void {
    const waiting = this.claimsWaiting.filter((w) => w.key === key);
    this.claimsWaiting = this.claimsWaiting.filter((w) => w.key !== key);
    for (const w of waiting) this.post({ rovSim: 1, type: 'claims', case: w.c, report, ...(w.id === undefined ? {} : { id: w.id }) });
  }

  // ---------------------------------------------------------------- requests

  private idOf(gen: number): { id?: RequestId } {
    const id = this.runIds.get(gen);
    return id === undefined ? {} : { id };
  }

  private resultMessage(r: RunResult, id: { id?: RequestId }): EmbedMessage {
    return { rovSim: 1, type: 'result', run: r.gen, preset: this.target.preset(), scenario: r.scenario, metrics: r.metrics, ...id };
  }

  private warn(why: string): void {
    if (this.warned >= WARNINGS) return;
    this.warned++;
    console.warn(`rov-sim embed: message ignored: ${why}${this.warned === WARNINGS ? ' (further ignored messages are not reported)' : ''}`);
  }

  private receive(e: MessageEvent): void {
    try {
      this.handle(e);
    } catch (err) {
      this.warn(`it could not be handled (${err instanceof Error ? err.message : String(err)})`);
    }
  }

  private handle(e: MessageEvent): void {
    if (e.source !== window.parent || window.parent === window) return this.warn('it does not come from the page around the embed');
    if (this.origin !== null && e.origin !== this.origin) return this.warn(`it comes from ${e.origin.slice(0, 80)}, not from ${this.origin}`);
    let size: number;
    try {
      size = JSON.stringify(e.data)?.length ?? 0;
    } catch {
      return this.warn('it is not JSON data');
    }
    if (size > MAX_MESSAGE) return this.warn(`it is larger than ${MAX_MESSAGE} characters as JSON (${size})`);
    const m: unknown = e.data;
    if (!isPlainObject(m) || m.rovSim !== API_VERSION || typeof m.type !== 'string') return this.warn(`it is not a rov-sim message ({rovSim: ${API_VERSION}, type, …})`);
    const id = m.id;
    if (id !== undefined && typeof id !== 'string' && typeof id !== 'number') return this.warn('its id is neither a string nor a number');
    const reply = id === undefined ? {} : { id };
    const fail = (path: string, message: string) => this.post({ rovSim: 1, type: 'error', path, message, ...reply });
    const started = (gen: number) => {
      this.runIds.set(gen, id);
      this.announced = gen;
      this.progressAt = performance.now();
      this.post({ rovSim: 1, type: 'status', state: 'running', run: gen, ...reply });
    };
    switch (m.type) {
      case 'set': {
        if (!Array.isArray(m.changes) || m.changes.length === 0) return fail('changes', 'changes must be a non-empty list of [path, value] pairs');
        let next: Scenario;
        try {
          next = applyPatch(this.target.config(), m.changes);
        } catch (err) {
          // Nothing is applied: the changes go in together or not at all.
          return fail('changes', err instanceof Error ? err.message : String(err));
        }
        return started(this.target.setConfig(next));
      }
      case 'preset': {
        const names = Object.keys(this.target.presets);
        if (typeof m.name !== 'string' || !names.includes(m.name)) return fail('name', `unknown preset "${String(m.name).slice(0, 40)}"; known: ${names.join(', ')}`);
        return started(this.target.loadPreset(m.name));
      }
      case 'run':
        return started(this.target.rerun());
      case 'getMetrics': {
        const r = this.target.latest();
        if (!r) return fail('', 'no run has finished yet');
        return this.post(this.resultMessage(r, reply));
      }
      case 'getClaims': {
        const [c, reading] = this.target.claimsFor();
        const report = this.target.claims(c, reading);
        if (report) return this.post({ rovSim: 1, type: 'claims', case: c, report, ...reply });
        this.claimsWaiting.push({ key: claimsKey(c, reading), c, id: id as RequestId | undefined });
        return;
      }
      case 'getState':
        return this.post({ rovSim: 1, type: 'state', hash: this.target.hash(), ...reply });
      default:
        return this.warn(`unknown type "${m.type.slice(0, 40)}"`);
    }
  }

  private post(m: EmbedMessage): void {
    if (window.parent === window) return;
    window.parent.postMessage(m, this.origin ?? '*');
  }
}
