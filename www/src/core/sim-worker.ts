// The simulation worker: owns the only wasm instance, so the page never blocks on the core.
// Runs are stepped in chunks; between chunks the worker yields to its event loop, where a newer
// `run` bumps `latest` and the run in flight stops at its next chunk boundary.
import init, {
  Simulation, channelUnit, checkClaims, preset, presets, stabilityConditions, validate, version,
} from '../../pkg/rov_sim.js';
import type { CfBsmcGains, ClaimsReport, Scenario } from '../../pkg/rov_sim.js';
import { claimsKey, type FromWorker, type LoopData, type StabilityEntry, type ToWorker } from './protocol';

// Steps per chunk: ~10 ms for Case 1's three loops, so a cancel lands within a frame or so.
const CHUNK = 5000;

// Worker globals typed narrowly: the project compiles against the DOM lib only.
const scope = self as unknown as {
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
  onmessage: ((e: MessageEvent<ToWorker>) => void) | null;
};
const post = (m: FromWorker, transfer: Transferable[] = []): void => scope.postMessage(m, transfer);

let latest = 0; // generation of the newest run asked for
let busy = false; // a run is stepping
const claimsQueue: { case: 1 | 2; reading: 'literal' | 'active' }[] = [];
const claimsCache = new Map<string, ClaimsReport>();

// A macrotask yield that is not clamped like nested setTimeout(0) (4 ms each).
const yieldChannel = new MessageChannel();
let yieldResolve: (() => void) | null = null;
yieldChannel.port1.onmessage = () => {
  const r = yieldResolve;
  yieldResolve = null;
  r?.();
};
const yieldToEvents = (): Promise<void> =>
  new Promise((r) => {
    yieldResolve = r;
    yieldChannel.port2.postMessage(0);
  });

const message = (e: unknown): string => (e instanceof Error ? e.message : String(e));

function stabilityOf(config: Scenario): StabilityEntry[] {
  const loops = Array.isArray(config?.loops) ? config.loops : [];
  return loops.map((l) => {
    if (!l || typeof l !== 'object' || l.controller?.type !== 'proposed') return null;
    try {
      return stabilityConditions(l.controller as CfBsmcGains);
    } catch (e) {
      return { error: message(e) };
    }
  });
}

async function run(gen: number, config: Scenario): Promise<void> {
  const started = performance.now();
  let report;
  try {
    report = validate(config);
  } catch (e) {
    report = { errors: [{ path: '', message: message(e) }], warnings: [] };
  }
  post({ type: 'validated', gen, report, stability: stabilityOf(config) });
  if (report.errors.length > 0) return;

  let sim: Simulation;
  try {
    sim = new Simulation(config);
  } catch (e) {
    post({ type: 'error', gen, message: message(e) });
    return;
  }
  try {
    while (sim.step(CHUNK).state === 'running') {
      post({ type: 'progress', gen, t: sim.time, tEnd: config.integrator.t_end, stepsDone: sim.stepsDone, totalSteps: sim.totalSteps });
      await yieldToEvents();
      if (gen !== latest) {
        post({ type: 'cancelled', gen });
        return;
      }
    }
    if (gen !== latest) {
      post({ type: 'cancelled', gen });
      return;
    }
    const loops: LoopData[] = [];
    const transfer: Transferable[] = [];
    for (const id of sim.loopIds()) {
      const names = sim.channelNames(id);
      const channels = names.map((n) => sim.channel(id, n));
      for (const c of channels) transfer.push(c.buffer);
      loops.push({ id, names, units: names.map((n) => channelUnit(n)), channels });
    }
    post({
      type: 'result', gen, scenario: sim.scenario(), metrics: sim.metrics(), loops,
      elapsedMs: sim.elapsedMs, wallMs: performance.now() - started,
    }, transfer);
  } catch (e) {
    post({ type: 'error', gen, message: message(e) });
  } finally {
    sim.free();
  }
}

// Claims run both paper cases (~0.5 s, one blocking call): only when no run is waiting.
function drainClaims(): void {
  while (!busy && claimsQueue.length > 0) {
    const job = claimsQueue.shift()!;
    const key = claimsKey(job.case, job.reading);
    try {
      let report = claimsCache.get(key);
      if (!report) {
        report = checkClaims(job.case, job.reading);
        claimsCache.set(key, report);
      }
      post({ type: 'claims', key, report });
    } catch (e) {
      post({ type: 'error', gen: null, message: `claims: ${message(e)}` });
    }
  }
}

let pending: { gen: number; config: Scenario } | null = null;

async function pump(): Promise<void> {
  if (busy) return;
  busy = true;
  while (pending) {
    const job = pending;
    pending = null;
    await run(job.gen, job.config);
  }
  busy = false;
  drainClaims();
}

async function boot(): Promise<void> {
  await init();
  const all: Record<string, Scenario> = {};
  for (const name of presets()) all[name] = preset(name);
  post({ type: 'ready', version: version(), presets: all });
}

const booted = boot().catch((e) => post({ type: 'error', gen: null, message: `could not start the wasm core: ${message(e)}` }));

scope.onmessage = (e) => {
  const msg = e.data;
  void booted.then(() => {
    if (msg.type === 'run') {
      latest = Math.max(latest, msg.gen);
      pending = { gen: msg.gen, config: msg.config };
      void pump();
    } else if (msg.type === 'claims') {
      claimsQueue.push({ case: msg.case, reading: msg.reading });
      if (!busy) drainClaims();
    }
  });
};
