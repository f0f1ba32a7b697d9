// The Robustness view: a map of one metric over one or two parameters, one heatmap per loop,
// computed by a pool of sweep workers from the Playground's configuration. The settings form
// never checks values itself: the core's `new Sweep(spec)` message is shown (from the planner
// worker, as the settings are typed). Clicking a cell opens that point's scenario in the
// Playground; the CSV is the core's own lines, so it equals `rov-sim sweep` byte for byte.
import type { Scenario, SweepSpec } from '../../pkg/rov_sim.js';
import { Planner, SweepPool, poolSize, type PointDone } from '../core/sweep-pool';
import type { SweepInfo } from '../core/sweep-protocol';
import { byId, clear, h } from '../shared/dom';
import { download } from '../shared/export';
import { fmt } from '../shared/format';
import { MapForm } from './map-form';
import { describePath } from './map-params';
import { DEFAULT_MAP, buildSpec, cloneMap, sameBase, seedsOf, type MapSettings } from './map-settings';
import { summaryCsv } from './montecarlo';
import { MapSet, fmtDuration, type MapRun } from './maps';
import { errorText } from '../shared/error-text';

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
  /**
   * Loop-steps per second per worker of the Playground's last run, measured on this machine as
   * loaded as it is now (null before one): the time estimate before a first map.
   */
  rate(): number | null;
}

const VALIDATE_MS = 300;
/** A running map's progress line is redrawn at most this often (ms), its maps at most every
 *  MAP_EVERY_MS: a full redraw of the maps costs the main thread ~10 ms, and the
 *  compositor as much again, taken from the workers on a 2-core machine. */
const DRAW_EVERY_MS = 250;
const MAP_EVERY_MS = 1000;
// Loop-steps per second per worker for the time estimate before a first map has measured it
// (three loops of 10⁵ RK4 steps take ~0.2 s in Chromium's wasm on this project's CI machine).
const GUESS_RATE = 1.5e6;

export class Robustness {
  settings: MapSettings = cloneMap(DEFAULT_MAP);
  private planner: Planner;
  private pool: SweepPool | null = null;
  private run: MapRun | null = null;
  private mapSet: MapSet;
  private form: MapForm;
  private choicesKey = '';
  private validateTimer = 0;
  private drawQueued = false;
  /** A redraw held back while points arrive (see `scheduleDraw`), and when the last redraw
   *  and the last redraw of the maps ran. */
  private drawTimer: ReturnType<typeof setTimeout> | null = null;
  private lastDraw = -Infinity;
  private lastMapDraw = -Infinity;
  /** The next redraw must include the maps. */
  private drawAll = false;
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
  private mcBtn = byId<HTMLButtonElement>('map-mc-csv');
  private mapsEl = byId('maps');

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
    this.mcBtn.addEventListener('click', () => this.exportSummary());
    let lastWidth = 0;
    new ResizeObserver(() => {
      const w = this.mapsEl.clientWidth;
      // Hidden (another tab): 0; shown again, the maps are redrawn at their width.
      if (w === 0) lastWidth = 0;
      else if (w !== lastWidth) {
        lastWidth = w;
        this.scheduleDraw();
      }
    }).observe(this.mapsEl);
    this.mapSet = new MapSet(this.mapsEl, byId('map-key'), (i) => void this.openPoint(i));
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
    // Anything drawn while the view was hidden was laid out at no width: draw it again.
    if (on) this.scheduleDraw();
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
    const seeds = seedsOf(this.settings);
    if (typeof seeds === 'string') {
      this.refuse(seeds);
      return;
    }
    const { spec, base } = this.currentSpec();
    const key = JSON.stringify(spec);
    this.summary.textContent = 'Checking the settings…';
    const v = await this.planner.validate(spec);
    if (v === null) return; // a newer check is on its way
    if (!v.ok) {
      this.refuse(v.message);
      return;
    }
    this.lastValid = { key, info: v };
    this.showIssue(null);
    const loops = spec.loops?.length ?? base.config.loops.length;
    const steps = Math.round(base.config.integrator.t_end / base.config.integrator.dt);
    const dims = v.axisValues.map((a) => a.length).join(' × ');
    const workers = Math.min(poolSize(), v.size);
    const played = this.host.rate();
    const rate = this.rate ?? played ?? GUESS_RATE;
    const secs = (v.size * loops * steps) / (rate * workers);
    const basis = this.rate ? '' : played ? ' (at the Playground’s last run’s speed)' : ' (a first guess)';
    const per = seeds > 1 ? ` (${seeds} seeds per cell)` : '';
    this.summary.textContent = `${dims} = ${v.size} point(s)${per} × ${loops} loop(s) = ${v.size * loops} runs of ${fmt(base.config.integrator.t_end)} s (${steps.toLocaleString('en')} steps each); about ${fmtDuration(secs)} on ${workers} worker(s)${basis}.`;
    this.summary.dataset.estimateS = secs.toFixed(3);
  }

  /** Settings that cannot run: the message, and no estimate. */
  private refuse(message: string): void {
    this.lastValid = null;
    this.showIssue(message);
    this.summary.textContent = '';
  }

  private showIssue(message: string | null): void {
    clear(this.issues);
    this.form.markInvalid(message);
    if (message) this.issues.append(h('span', { class: 'error' }, message));
  }

  // ---------------------------------------------------------------- running

  private start(): void {
    const seeds = seedsOf(this.settings);
    if (typeof seeds === 'string') {
      this.showIssue(seeds);
      this.setStatus('error', `The map could not run: ${seeds}`);
      return;
    }
    this.pool?.cancel();
    const { spec, base } = this.currentSpec();
    const key = JSON.stringify(spec);
    const known = this.lastValid?.key === key ? this.lastValid.info.size : Infinity;
    const workers = Math.max(1, Math.min(poolSize(), known));
    const ids = new Set(spec.loops ?? []);
    this.run = {
      spec,
      loops: base.config.loops.filter((l) => ids.has(l.id)).map((l) => l.id),
      info: null,
      rows: [],
      csv: [],
      done: 0,
      t0: performance.now(),
      wallMs: null,
      workers,
      axes: spec.axes
        .slice(0, seeds > 1 ? -1 : undefined)
        .map((a) => describePath(a.path, this.form.choices) ?? { label: a.path, unit: '?' }),
      seeds,
      state: 'starting',
    };
    const run = this.run;
    this.opened = null;
    this.runBtn.disabled = true;
    this.cancelBtn.disabled = false;
    this.csvBtn.disabled = true;
    this.mcBtn.disabled = true;
    this.updateStale();
    this.setStatus('running', `Starting ${workers} worker(s)…`);
    // Each event is ignored once another map has started.
    const mine =
      <A extends unknown[]>(f: (...args: A) => void) =>
      (...args: A) => {
        if (this.run === run) f(...args);
      };
    this.pool = new SweepPool(spec, workers, {
      ready: mine((info: SweepInfo) => this.ready(run, info)),
      point: mine((p: PointDone) => {
        run.rows[p.index] = p.rows;
        run.csv[p.index] = p.csv;
        run.done++;
        this.scheduleDraw(true);
      }),
      done: mine(() => this.done(run)),
      failed: mine((message: string) => {
        run.state = 'error';
        this.pool = null;
        this.finishButtons();
        this.showIssue(message);
        this.setStatus('error', `The map could not run: ${message}`);
      }),
    });
  }

  /** The workers know the sweep's size: the maps are laid out, empty. */
  private ready(run: MapRun, info: SweepInfo): void {
    run.info = info;
    run.rows = new Array(info.size).fill(null);
    run.csv = new Array(info.size).fill(null);
    run.state = 'running';
    this.showIssue(null);
    this.mapSet.setup(run);
    this.progress.max = info.size;
    this.scheduleDraw();
  }

  /** Every point is in: draw, then report finished on the frame after (the tests and perf script wait on it). */
  private done(run: MapRun): void {
    run.state = 'finished';
    this.pool = null;
    const steps = run.spec.base.integrator.t_end / run.spec.base.integrator.dt;
    this.scheduleDraw();
    requestAnimationFrame(() =>
      setTimeout(() => {
        if (this.run === run) this.finished(run, steps);
      }, 0),
    );
  }

  private finished(run: MapRun, steps: number): void {
    const wallMs = performance.now() - run.t0;
    run.wallMs = wallMs;
    const n = run.info?.size ?? 0;
    this.rate = (n * run.loops.length * steps) / (wallMs / 1000) / run.workers;
    this.finishButtons();
    this.csvBtn.disabled = false;
    this.mcBtn.disabled = run.seeds < 2;
    const pps = n / (wallMs / 1000);
    this.setStatus(
      'finished',
      `Finished: ${n} point(s) × ${run.loops.length} loop(s) in ${fmtDuration(wallMs / 1000)} (${pps.toFixed(2)} points/s, ${run.workers} worker(s)).`,
    );
    Object.assign(this.status.dataset, {
      wallMs: wallMs.toFixed(0),
      workers: String(run.workers),
      points: String(n),
      pointsPerS: pps.toFixed(3),
    });
  }

  private cancel(): void {
    if (!this.pool || !this.run) return;
    this.pool.cancel();
    this.pool = null;
    const run = this.run;
    run.state = 'cancelled';
    this.finishButtons();
    this.csvBtn.disabled = run.done === 0;
    this.setStatus(
      'cancelled',
      `Cancelled after ${run.done} of ${run.info?.size ?? '?'} point(s), ${fmtDuration((performance.now() - run.t0) / 1000)}; the cells computed so far are shown${run.done ? ', and their rows are in the CSV' : ''}.`,
    );
    this.scheduleDraw();
  }

  private finishButtons(): void {
    this.runBtn.disabled = false;
    this.cancelBtn.disabled = true;
  }

  private setStatus(state: string, text: string): void {
    this.status.dataset.state = state;
    if (state !== 'finished')
      for (const k of ['wallMs', 'workers', 'points', 'pointsPerS']) delete this.status.dataset[k];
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
    this.stale.hidden =
      !r ||
      sameBase(
        r.spec.base,
        now,
        r.spec.axes.map((a) => a.path),
      ) ||
      this.opened === JSON.stringify(now);
  }

  // ---------------------------------------------------------------- maps
  /**
   * Redraws on the next frame. While a map runs, points arrive every few milliseconds, and
   * each redraw of the maps repaints every cell: on a 2-core machine that main-thread time
   * (and the compositor's) is taken from the two workers. So a finished point (`point`)
   * redraws the progress line at most every DRAW_EVERY_MS and the maps at most every
   * MAP_EVERY_MS; anything else (the start and the end of a run, a display change, a
   * cancellation) redraws everything on the next frame, and overtakes a redraw held back.
   */
  private scheduleDraw(point = false): void {
    const held = point && this.run?.state === 'running';
    const wait = held ? this.lastDraw + DRAW_EVERY_MS - performance.now() : 0;
    if (!held) this.drawAll = true;
    if (wait <= 0 && this.drawTimer !== null) {
      clearTimeout(this.drawTimer);
      this.drawTimer = null;
      this.drawQueued = false;
    }
    if (this.drawQueued) return;
    this.drawQueued = true;
    const frame = () =>
      requestAnimationFrame(() => {
        this.drawQueued = false;
        const run = this.run;
        if (!run?.info) return;
        const now = performance.now();
        this.lastDraw = now;
        if (run.state === 'running') this.progressText(run);
        if (!this.drawAll && now - this.lastMapDraw < MAP_EVERY_MS) return;
        this.drawAll = false;
        this.lastMapDraw = now;
        this.mapSet.draw(run, this.settings);
      });
    if (wait > 0) {
      this.drawTimer = setTimeout(() => {
        this.drawTimer = null;
        frame();
      }, wait);
    } else frame();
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
      this.showIssue(`could not open point ${i}: ${errorText(e)}`);
    }
  }

  /** The map as `rov-sim sweep` writes it: header, then every point's rows in index order. */
  /** The map's CSV: every point of a finished map, or the points a cancelled one computed (in order). */
  csvText(): string | null {
    const run = this.run;
    if (!run?.info) return null;
    if (run.state === 'finished' && run.csv.every((c) => c !== null)) return `${run.info.header}\n${run.csv.join('')}`;
    if (run.state === 'cancelled' && run.done > 0)
      return `${run.info.header}\n${run.csv.filter((c) => c !== null).join('')}`;
    return null;
  }

  private exportCsv(): void {
    const text = this.csvText();
    const name = this.run?.state === 'cancelled' ? 'rov-sim_map-partial.csv' : 'rov-sim_map.csv';
    if (text) download(name, new Blob([text], { type: 'text/csv' }));
  }

  /** With seeds per cell: the summary over the seeds, as `rov-sim summary --band` writes it. */
  private exportSummary(): void {
    const run = this.run;
    if (run?.state !== 'finished' || run.seeds < 2) return;
    const text = summaryCsv(run, this.settings.band);
    download('rov-sim_map-summary.csv', new Blob([text], { type: 'text/csv' }));
  }

  private exportSpec(): void {
    const spec = this.run?.state === 'finished' ? this.run.spec : this.currentSpec().spec;
    download('rov-sim_map-spec.json', new Blob([`${JSON.stringify(spec, null, 2)}\n`], { type: 'application/json' }));
  }
}

// What the form's choices depend on: the base's loops (and which run), disturbance and reference types.
const baseKey = (b: Base): string =>
  JSON.stringify([
    b.config.loops.map((l) => [l.id, l.observer.type, l.controller.type]),
    b.running,
    b.config.disturbance.type,
    b.config.reference.type,
  ]);
