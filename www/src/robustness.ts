// The Robustness view: a map of one metric over one or two parameters, one heatmap per loop,
// computed by a pool of sweep workers from the Playground's configuration. The settings form
// never checks values itself: the core's `new Sweep(spec)` message is shown (from the planner
// worker, as the settings are typed). Clicking a cell opens that point's scenario in the
// Playground; the CSV is the core's own lines, so it equals `rov-sim sweep` byte for byte.
import type { Scenario, SweepRow, SweepSpec } from '../pkg/rov_sim.js';
import { lutCanvas, makeScale, type Scale } from './colormap';
import { byId, clear, h, lineSample, nextId } from './dom';
import { download } from './export';
import { fmt, loopStyle } from './format';
import { Heatmap, drawCell, type CellState } from './heatmap';
import { MapForm, short } from './map-form';
import { columnOf, describePath, metricGroup, metricName, metricUnit, unitText } from './map-params';
import { DEFAULT_MAP, buildSpec, cloneMap, sameBase, type MapSettings } from './map-settings';
import { CONTROLLER_LABEL, OBSERVER_LABEL } from './params';
import { Planner, SweepPool, poolSize, type PointDone } from './sweep-pool';
import type { SweepInfo } from './sweep-protocol';

export interface Base {
  config: Scenario;
  /** Ids of the loops the Playground runs (its default loop selection). */
  running: string[];
  /** What the base is, for people (preset and edits). */
  description: string;
}

export interface RobustnessHost {
  base(): Base;
  /** Show this scenario in the Playground and run it. */
  open(s: Scenario): void;
  /** The settings changed: rewrite the link. */
  changed(): void;
}

interface MapRun {
  spec: SweepSpec;
  loops: string[];
  info: SweepInfo | null;
  rows: (SweepRow[] | null)[];
  csv: (string | null)[];
  done: number;
  t0: number;
  wallMs: number | null;
  workers: number;
  axes: { label: string; unit: string }[];
  state: 'starting' | 'running' | 'finished' | 'cancelled' | 'error';
}

interface MapView {
  id: string;
  hm: Heatmap;
  fig: HTMLElement;
  host: HTMLElement;
  tip: HTMLElement;
  range: HTMLElement;
  readout: HTMLElement;
}

const VALIDATE_MS = 300;
// Loop-steps per second per worker for the time estimate before a first map has measured it
// (three loops of 10⁵ RK4 steps take ~0.2 s in Chromium's wasm on this project's CI machine).
const GUESS_RATE = 1.5e6;

export class Robustness {
  settings: MapSettings = cloneMap(DEFAULT_MAP);
  private planner: Planner;
  private pool: SweepPool | null = null;
  private run: MapRun | null = null;
  private maps: MapView[] = [];
  private form: MapForm;
  private choicesKey = '';
  private validateTimer = 0;
  private drawQueued = false;
  private visible = false;
  private dirtyBase = true;
  private rate: number | null = null; // measured loop-steps/s per worker
  private lastValid: { key: string; info: SweepInfo } | null = null;
  private opened: string | null = null; // the last cell opened in the Playground, as JSON

  private issues = byId('map-issues');
  private summary = byId('map-summary');
  private baseEl = byId('map-base');
  private stale = byId('map-stale');
  private status = byId('map-status');
  private statusText = byId('map-status-text');
  private progress = byId<HTMLProgressElement>('map-progress');
  private runBtn = byId<HTMLButtonElement>('map-run');
  private cancelBtn = byId<HTMLButtonElement>('map-cancel');
  private csvBtn = byId<HTMLButtonElement>('map-csv');
  private specBtn = byId<HTMLButtonElement>('map-spec');
  private mapsEl = byId('maps');
  private keyEl = byId('map-key');

  constructor(private host: RobustnessHost) {
    this.planner = new Planner((m) => this.showIssue(m));
    this.form = new MapForm(byId<HTMLFormElement>('map-form'), {
      changed: (kind, now) => {
        this.host.changed();
        if (kind === 'display') this.scheduleDraw();
        else this.validateSoon(now ? 0 : VALIDATE_MS);
      },
    });
    this.runBtn.addEventListener('click', () => this.start());
    this.cancelBtn.addEventListener('click', () => this.cancel());
    this.csvBtn.addEventListener('click', () => this.exportCsv());
    this.specBtn.addEventListener('click', () => this.exportSpec());
    let lastWidth = 0;
    new ResizeObserver(() => {
      const w = this.mapsEl.clientWidth;
      if (w !== lastWidth && w > 0) {
        lastWidth = w;
        this.scheduleDraw();
      }
    }).observe(this.mapsEl);
    this.renderKey();
    this.setStatus('idle', 'Set the map up and press Run map.');
  }

  /** New settings (from a link). */
  setSettings(m: MapSettings): void {
    this.settings = cloneMap(m);
    this.renderForm(this.host.base());
    this.scheduleDraw();
    // Checked when the view is shown: the planner's work waits until someone looks.
    this.dirtyBase = true;
    if (this.visible) this.refreshBase();
  }

  /** The Playground's configuration changed. */
  baseChanged(): void {
    this.dirtyBase = true;
    if (this.visible) this.refreshBase();
  }

  shown(on: boolean): void {
    this.visible = on;
    if (on && this.dirtyBase) this.refreshBase();
  }

  private refreshBase(): void {
    this.dirtyBase = false;
    const b = this.host.base();
    this.baseEl.textContent = `Base scenario: ${b.description}. Every grid point is this scenario with the map's parameters set; the loops below are its loops.`;
    // The parameter list depends on the base's loops and types only: keep the form (and the
    // focus in it) unless those changed.
    if (baseKey(b) !== this.choicesKey) this.renderForm(b);
    this.updateStale();
    this.validateSoon();
  }

  private renderForm(b: Base): void {
    this.choicesKey = baseKey(b);
    this.form.render(this.settings, b);
  }

  // ---------------------------------------------------------------- validation

  private currentSpec(): { spec: SweepSpec; base: Base } {
    const base = this.host.base();
    return { spec: buildSpec(this.settings, base.config, base.running), base };
  }

  private validateSoon(ms = VALIDATE_MS): void {
    clearTimeout(this.validateTimer);
    this.validateTimer = window.setTimeout(() => void this.validate(), ms);
  }

  private async validate(): Promise<void> {
    const { spec, base } = this.currentSpec();
    const key = JSON.stringify(spec);
    this.summary.textContent = 'Checking the settings…';
    const v = await this.planner.validate(spec);
    if (v === null) return; // a newer check is on its way
    if (!v.ok) {
      this.lastValid = null;
      this.showIssue(v.message);
      this.summary.textContent = '';
      return;
    }
    this.lastValid = { key, info: v };
    this.showIssue(null);
    const loops = spec.loops?.length ?? base.config.loops.length;
    const steps = Math.round(base.config.integrator.t_end / base.config.integrator.dt);
    const dims = v.axisValues.map((a) => a.length).join(' × ');
    const workers = Math.min(poolSize(), v.size);
    const secs = (v.size * loops * steps) / ((this.rate ?? GUESS_RATE) * workers);
    this.summary.textContent = `${dims} = ${v.size} point(s) × ${loops} loop(s) = ${v.size * loops} runs of ${fmt(base.config.integrator.t_end)} s (${steps.toLocaleString('en')} steps each); about ${fmtDuration(secs)} on ${workers} worker(s)${this.rate ? '' : ' (a first guess)'}.`;
  }

  private showIssue(message: string | null): void {
    clear(this.issues);
    this.form.markInvalid(message);
    if (message) this.issues.append(h('span', { class: 'error' }, message));
  }

  // ---------------------------------------------------------------- running

  private start(): void {
    this.pool?.cancel();
    const { spec, base } = this.currentSpec();
    const key = JSON.stringify(spec);
    const known = this.lastValid?.key === key ? this.lastValid.info.size : Infinity;
    const workers = Math.max(1, Math.min(poolSize(), known));
    const ids = new Set(spec.loops ?? []);
    this.run = {
      spec, loops: base.config.loops.filter((l) => ids.has(l.id)).map((l) => l.id),
      info: null, rows: [], csv: [], done: 0, t0: performance.now(), wallMs: null, workers,
      axes: spec.axes.map((a) => describePath(a.path, this.form.choices) ?? { label: a.path, unit: '?' }),
      state: 'starting',
    };
    const run = this.run;
    this.opened = null;
    this.runBtn.disabled = true;
    this.cancelBtn.disabled = false;
    this.csvBtn.disabled = true;
    this.updateStale();
    this.setStatus('running', `Starting ${workers} worker(s)…`);
    this.pool = new SweepPool(spec, workers, {
      ready: (info) => {
        if (this.run !== run) return;
        run.info = info;
        run.rows = new Array(info.size).fill(null);
        run.csv = new Array(info.size).fill(null);
        run.state = 'running';
        this.showIssue(null);
        this.setupMaps();
        this.progress.max = info.size;
        this.scheduleDraw();
      },
      point: (p: PointDone) => {
        if (this.run !== run) return;
        run.rows[p.index] = p.rows;
        run.csv[p.index] = p.csv;
        run.done++;
        this.scheduleDraw();
      },
      done: () => {
        if (this.run !== run) return;
        run.state = 'finished';
        this.pool = null;
        const steps = run.spec.base.integrator.t_end / run.spec.base.integrator.dt;
        // Draw, then report finished on the frame after (the tests and perf script wait on it).
        this.scheduleDraw();
        requestAnimationFrame(() => setTimeout(() => {
          if (this.run !== run) return;
          run.wallMs = performance.now() - run.t0;
          const n = run.info?.size ?? 0;
          this.rate = (n * run.loops.length * steps) / (run.wallMs / 1000) / run.workers;
          this.finishButtons();
          this.csvBtn.disabled = false;
          const pps = n / (run.wallMs / 1000);
          this.setStatus('finished', `Finished: ${n} point(s) × ${run.loops.length} loop(s) in ${fmtDuration(run.wallMs / 1000)} (${pps.toFixed(2)} points/s, ${run.workers} worker(s)).`);
          Object.assign(this.status.dataset, { wallMs: run.wallMs.toFixed(0), workers: String(run.workers), points: String(n), pointsPerS: pps.toFixed(3) });
        }, 0));
      },
      failed: (message) => {
        if (this.run !== run) return;
        run.state = 'error';
        this.pool = null;
        this.finishButtons();
        this.showIssue(message);
        this.setStatus('error', `The map could not run: ${message}`);
      },
    });
  }

  private cancel(): void {
    if (!this.pool || !this.run) return;
    this.pool.cancel();
    this.pool = null;
    const run = this.run;
    run.state = 'cancelled';
    this.finishButtons();
    this.setStatus('cancelled', `Cancelled after ${run.done} of ${run.info?.size ?? '?'} point(s), ${fmtDuration((performance.now() - run.t0) / 1000)}; the cells computed so far are shown. The CSV needs a complete map.`);
    this.scheduleDraw();
  }

  private finishButtons(): void {
    this.runBtn.disabled = false;
    this.cancelBtn.disabled = true;
  }

  private setStatus(state: string, text: string): void {
    this.status.dataset.state = state;
    if (state !== 'finished') for (const k of ['wallMs', 'workers', 'points', 'pointsPerS']) delete this.status.dataset[k];
    this.statusText.textContent = text;
    this.progress.hidden = state !== 'running';
  }

  private progressText(run: MapRun): void {
    const n = run.info?.size ?? 0;
    const el = (performance.now() - run.t0) / 1000;
    this.progress.value = run.done;
    const left = run.done > 0 ? fmtDuration((el / run.done) * (n - run.done)) : '…';
    this.statusText.textContent = `Running: ${run.done} of ${n} points (${n ? Math.floor((100 * run.done) / n) : 0} %), ${fmtDuration(el)} elapsed, about ${left} left; ${run.workers} worker(s).`;
  }

  private updateStale(): void {
    const r = this.run;
    const now = this.host.base().config;
    // Fresh while the base differs only in the swept parameters, or is a cell opened from it.
    this.stale.hidden = !r || sameBase(r.spec.base, now, r.spec.axes.map((a) => a.path)) || this.opened === JSON.stringify(now);
  }

  // ---------------------------------------------------------------- maps

  private setupMaps(): void {
    const run = this.run!;
    clear(this.mapsEl);
    const baseLoops = run.spec.base.loops;
    this.maps = run.loops.map((id) => {
      const i = baseLoops.findIndex((l) => l.id === id);
      const l = baseLoops[i];
      const st = loopStyle(i);
      const readout = h('p', { class: 'map-readout', id: nextId('mro'), 'aria-live': 'polite' }, 'Hover a cell, or focus the map and use the arrow keys; click or Enter opens the point in the Playground.');
      const tip = h('div', { class: 'map-tip', role: 'tooltip', id: nextId('mtip'), hidden: true });
      const mapHost = h('div', { class: 'map-host' });
      const range = h('p', { class: 'map-range' });
      const fig = h('figure', { class: 'map', 'data-loop': id },
        h('figcaption', {}, lineSample(st.color, st.dash, 3), ' ', h('code', {}, id), ` — ${short(OBSERVER_LABEL[l.observer.type])} + ${short(CONTROLLER_LABEL[l.controller.type])}`),
        mapHost, range, readout);
      const hm = new Heatmap(mapHost, `heat map of ${id}`, {
        active: (p) => this.showPoint(view, p),
        open: (p) => void this.openPoint(p),
      });
      hm.canvas.setAttribute('aria-describedby', readout.id);
      mapHost.append(tip);
      const view: MapView = { id, hm, fig, host: mapHost, tip, range, readout };
      this.mapsEl.append(fig);
      return view;
    });
  }

  private scheduleDraw(): void {
    if (this.drawQueued) return;
    this.drawQueued = true;
    requestAnimationFrame(() => {
      this.drawQueued = false;
      this.draw();
    });
  }

  private cell(run: MapRun, i: number, id: string, col: number): { state: CellState; value: number | null; row: SweepRow | null } {
    const row = run.rows[i]?.find((r) => r.loop_id === id) ?? null;
    if (!row) return { state: 'pending', value: null, row };
    const v = col >= 0 ? row.metrics[col] : null;
    const value = typeof v === 'number' && Number.isFinite(v) ? v : null;
    if (row.status.state === 'diverged') return { state: 'diverged', value, row };
    return { state: value === null ? 'missing' : 'value', value, row };
  }

  private draw(): void {
    const run = this.run;
    if (!run?.info) return;
    if (run.state === 'running') this.progressText(run);
    const g = metricGroup(this.settings.metric);
    const col = run.info.columns.indexOf(columnOf(g, this.settings.dof));
    const unit = metricUnit(g, this.settings.dof);
    const n = run.info.size;
    const log = this.settings.color === 'log';
    const perLoop = this.maps.map((m) => {
      const values: number[] = [];
      let diverged = 0, missing = 0, pending = 0;
      for (let i = 0; i < n; i++) {
        const c = this.cell(run, i, m.id, col);
        if (c.state === 'value') values.push(c.value!);
        else if (c.state === 'diverged') diverged++;
        else if (c.state === 'missing') missing++;
        else pending++;
      }
      return { values, diverged, missing, pending, own: makeScale(values, log) };
    });
    const shared = this.settings.scale === 'shared' ? makeScale(perLoop.flatMap((p) => p.values), log) : null;
    const [xs, ys = []] = run.info.axisValues;
    const [ax, ay] = run.axes;
    this.maps.forEach((m, k) => {
      const p = perLoop[k];
      const scale: Scale | null = this.settings.scale === 'shared' ? shared : p.own;
      m.hm.set({
        xs, ys,
        xTitle: axisTitle(ax),
        yTitle: ay ? axisTitle(ay) : '',
        barTitle: `${metricName(g, this.settings.dof)} (${unitText(unit)})`,
        state: (i) => this.cell(run, i, m.id, col).state,
        value: (i) => this.cell(run, i, m.id, col).value,
        scale,
      });
      const parts: string[] = [];
      if (p.own) {
        const ratio = p.own.lo > 0 ? ` (×${fmt(p.own.hi / p.own.lo, 3)})` : '';
        parts.push(`This loop: ${fmt(p.own.lo)} to ${fmt(p.own.hi)} ${unit}${ratio} over ${p.values.length} point(s).`);
      } else parts.push(p.pending === n ? 'Not computed yet.' : `No value at any point: ${g.missing}.`);
      if (scale) {
        parts.push(`Colour (${this.settings.scale === 'shared' ? 'shared by all maps' : 'this map’s own'}, ${scale.log ? 'log' : 'linear'}${log && !scale.log ? ', as some values are ≤ 0' : ''}): ${fmt(scale.lo)} ${unit} dark purple to ${fmt(scale.hi)} ${unit} yellow.`);
      }
      parts.push(`${p.diverged} diverged, ${p.missing} without a value${p.pending ? `, ${p.pending} not computed yet` : ''}.`);
      m.range.textContent = parts.join(' ');
      m.hm.canvas.setAttribute('aria-label', `heat map of ${m.id}: ${metricName(g, this.settings.dof)} over ${run.axes.map((a) => a.label).join(' and ')}; arrow keys move between cells, Enter opens the cell in the Playground`);
      Object.assign(m.fig.dataset, {
        lo: p.own ? String(p.own.lo) : '', hi: p.own ? String(p.own.hi) : '', diverged: String(p.diverged), missing: String(p.missing), pending: String(p.pending),
        scaleLo: scale ? String(scale.lo) : '', scaleHi: scale ? String(scale.hi) : '', scaleLog: scale ? String(scale.log) : '',
      });
    });
  }

  private pointValues(run: MapRun, i: number): number[] {
    const axes = run.info?.axisValues ?? [];
    const out: number[] = [];
    let rest = i;
    for (let k = axes.length - 1; k >= 0; k--) {
      out[k] = axes[k][rest % axes[k].length];
      rest = Math.floor(rest / axes[k].length);
    }
    return out;
  }

  describe(id: string, i: number): string {
    const run = this.run;
    if (!run?.info) return '';
    const g = metricGroup(this.settings.metric);
    const col = run.info.columns.indexOf(columnOf(g, this.settings.dof));
    const unit = metricUnit(g, this.settings.dof);
    const c = this.cell(run, i, id, col);
    const where = this.pointValues(run, i).map((v, k) => `${run.axes[k].label} = ${fmtWithUnit(v, run.axes[k].unit)}`).join(', ');
    const lines = [`${id}, grid index ${i} of ${run.info.size} points: ${where}`];
    const name = metricName(g, this.settings.dof);
    if (c.state === 'pending') lines.push(`${name}: not computed yet`);
    else if (c.value !== null) lines.push(`${name} = ${fmt(c.value)} ${unit}${c.state === 'diverged' ? ' (until the divergence)' : ''}`);
    else lines.push(`${name}: no value (${g.missing})`);
    const s = c.row?.status as { state: string; t?: number; cause?: string } | undefined;
    if (s) lines.push(s.state === 'diverged' ? `status: diverged at t = ${fmt(s.t)} s (${s.cause ?? 'cause not given'})` : `status: ${s.state}`);
    lines.push('Click or press Enter to open it in the Playground.');
    return lines.join('\n');
  }

  private showPoint(m: MapView, i: number | null): void {
    if (i === null) {
      m.tip.hidden = true;
      return;
    }
    const text = this.describe(m.id, i);
    m.readout.textContent = text;
    m.tip.textContent = text;
    m.tip.hidden = false;
    const c = m.hm.centre(i);
    if (!c) return;
    // Beside the cell, flipped to stay inside the map.
    const w = m.tip.offsetWidth;
    const hh = m.tip.offsetHeight;
    const W = m.host.clientWidth;
    const left = c.x + 14 + w <= W ? c.x + 14 : Math.max(0, c.x - 14 - w);
    const top = Math.max(0, c.y - hh - 10);
    m.tip.style.left = `${left}px`;
    m.tip.style.top = `${top}px`;
  }

  private async openPoint(i: number): Promise<void> {
    const run = this.run;
    if (!run) return;
    try {
      const s = await this.planner.scenario(run.spec, i);
      if (this.run !== run) return;
      this.opened = JSON.stringify(s);
      this.host.open(s);
    } catch (e) {
      this.showIssue(`could not open point ${i}: ${e instanceof Error ? e.message : String(e)}`);
    }
  }

  private renderKey(): void {
    const swatch = (st: CellState) => {
      const c = h('canvas', { class: 'swatch', width: 36, height: 36, 'aria-hidden': 'true' });
      const ctx = c.getContext('2d');
      if (ctx) drawCell(ctx, st, null, 0, 0, 36, 36, 2);
      return c;
    };
    clear(this.keyEl);
    this.keyEl.append(h('ul', {},
      h('li', {}, ramp(), ' colour: the metric, viridis (colour-blind safe), dark purple = low, yellow = high'),
      h('li', {}, swatch('diverged'), ' ✕ diverged (left the divergence bound; hover for the time)'),
      h('li', {}, swatch('missing'), ' hatched: finished, but the metric has no value there'),
      h('li', {}, swatch('pending'), ' plain grey: not computed (yet)')));
  }

  // ---------------------------------------------------------------- exports

  /** The map as `rov-sim sweep` writes it: header, then every point's rows in index order. */
  csvText(): string | null {
    const run = this.run;
    if (!run?.info || run.state !== 'finished' || run.csv.some((c) => c === null)) return null;
    return `${run.info.header}\n${run.csv.join('')}`;
  }

  private exportCsv(): void {
    const text = this.csvText();
    if (text) download('rov-sim_map.csv', new Blob([text], { type: 'text/csv' }));
  }

  private exportSpec(): void {
    const spec = this.run?.state === 'finished' ? this.run.spec : this.currentSpec().spec;
    download('rov-sim_map-spec.json', new Blob([JSON.stringify(spec, null, 2) + '\n'], { type: 'application/json' }));
  }
}

// What the form's choices depend on: the base's loops (and which run), disturbance and reference types.
const baseKey = (b: Base): string =>
  JSON.stringify([b.config.loops.map((l) => [l.id, l.observer.type, l.controller.type]), b.running, b.config.disturbance.type, b.config.reference.type]);

function ramp(): HTMLCanvasElement {
  const c = h('canvas', { class: 'ramp', width: 256, height: 1, 'aria-hidden': 'true' });
  c.getContext('2d')?.drawImage(lutCanvas(), 0, 0);
  return c;
}


const axisTitle = (a: { label: string; unit: string }): string => `${a.label} (${a.unit === '?' ? 'unit of the config field' : unitText(a.unit)})`;

const fmtWithUnit = (v: number, unit: string): string => (unit === '' || unit === '?' ? fmt(v) : `${fmt(v)} ${unit}`);

function fmtDuration(s: number): string {
  if (!Number.isFinite(s)) return '…';
  if (s < 60) return `${s.toFixed(s < 10 ? 1 : 0)} s`;
  const m = Math.floor(s / 60);
  return `${m} min ${Math.round(s - 60 * m)} s`;
}
