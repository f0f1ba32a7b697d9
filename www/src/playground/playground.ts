// The Playground view: the parameter form, the run of the current configuration in the
// worker, and what a result shows (plots, top view, metrics, claims, stability, legend,
// downloads). Every number comes from the core through core/.
import type { Compensation, Scenario } from '../../pkg/rov_sim.js';
import type { FromWorker, RunResult, StabilityEntry } from '../core/protocol';
import type { Runner } from '../core/runner';
import { showAlert } from '../shared/alert';
import { byId, clear, h, lineSample } from '../shared/dom';
import { downloadCsv, downloadJson } from '../shared/export';
import { loopStyle, type LoopStyle } from '../shared/format';
import { clone } from '../shared/paths';
import type { Panel } from '../shared/share';
import { Animation } from './animation';
import { Controls, PRESET_LABELS, type AppState, type EditKind } from './controls/form';
import { Plots, type PlotLoop } from './plots/plots';
import { downloadPng } from './plots/png';
import { renderClaims, renderMetrics, renderStability } from './tables';

const DEBOUNCE_MS = 250;

export interface PlaygroundHost {
  /** The configuration changed (or a run was asked for): rewrite the link, tell other views. */
  changed(): void;
  coreVersion(): string;
}

export function presetState(presets: Record<string, Scenario>, name: string): AppState {
  return { preset: name, config: clone(presets[name]), off: new Set(), log: false, logEst: false };
}

export class Playground {
  state!: AppState;
  /** The run in flight came from a link: a validation error falls back to the preset. */
  fromLink = false;
  private controls!: Controls;
  private plots: Plots;
  private anim: Animation | null = null;
  private lastResult: RunResult | null = null;
  private lastRunJson = '';
  private loopIndex: number[] = []; // run-config loop index → state loop index, per current run
  private debounce = 0;
  private editStarted: number | null = null; // first edit since the last run was asked for
  private runAskedAt = 0;
  private statusEl = byId('status');
  private statusText = byId('status-text');
  private progress = byId<HTMLProgressElement>('progress');

  constructor(
    private runner: Runner,
    private presets: Record<string, Scenario>,
    panels: Record<Panel, HTMLElement | null>,
    embed: boolean,
    private host: PlaygroundHost,
  ) {
    this.plots = new Plots(panels, embed);
    if (panels.animation) this.anim = new Animation(panels.animation, (t) => this.plots.setTime(t));
    this.listen();
  }

  /** Shows `state` (from a link or a map cell) in the form and runs it. */
  load(state: AppState, fromLink: boolean): void {
    this.state = state;
    this.fromLink = fromLink;
    this.controls = new Controls(byId('controls'), this.state, this.presets, (k, now) => this.onEdit(k, now));
    this.controls.render();
    this.syncToggles();
    this.requestRun(true);
  }

  /** A map cell's scenario (the core's, only the map's loops) becomes the configuration. */
  openScenario(s: Scenario): void {
    this.state.config = s;
    this.state.off = new Set();
    this.fromLink = false;
    this.controls.render();
    byId('results').focus({ preventScroll: true });
    this.requestRun(true);
  }

  /** The configuration that runs: switched-off loops left out. */
  runConfig(): { config: Scenario; index: number[] } {
    const config = clone(this.state.config);
    const index: number[] = [];
    config.loops = this.state.config.loops.filter((_, i) => {
      if (this.state.off.has(i)) return false;
      index.push(i);
      return true;
    });
    return { config, index };
  }

  private setStatus(s: 'loading' | 'running' | 'finished' | 'invalid' | 'error', text: string): void {
    this.statusEl.dataset.state = s;
    this.statusText.textContent = text;
    this.progress.hidden = s !== 'running';
  }

  requestRun(force = false): void {
    clearTimeout(this.debounce);
    this.host.changed();
    const { config, index } = this.runConfig();
    const json = JSON.stringify(config);
    if (!force && json === this.lastRunJson) {
      this.editStarted = null;
      return;
    }
    this.lastRunJson = json;
    this.loopIndex = index;
    // The edit that asked for this run (or the page's start, for the first run).
    this.runAskedAt = this.editStarted ?? (this.lastResult ? performance.now() : 0);
    this.editStarted = null;
    this.runner.run(config);
    this.progress.value = 0;
    this.setStatus('running', 'Running…');
  }

  private onEdit(kind: EditKind, now: boolean): void {
    this.editStarted ??= performance.now();
    this.fromLink = false;
    if (kind === 'structure') this.controls.render();
    clearTimeout(this.debounce);
    if (now) this.requestRun();
    else this.debounce = window.setTimeout(() => this.requestRun(), DEBOUNCE_MS);
  }

  private stylesOf(ids: string[]): Map<string, LoopStyle> {
    const m = new Map<string, LoopStyle>();
    ids.forEach((id, k) => m.set(id, loopStyle(this.loopIndex[k] ?? k)));
    return m;
  }

  showClaims(): void {
    const root = byId('claims');
    const c = this.state.preset === 'case2' ? 2 : 1;
    const reading: Compensation = this.controls.reading() ?? 'literal';
    const report = this.runner.claims(c, reading);
    const note = `Computed by the core from the paper’s own configurations (not your edits): claims 1–4 on case ${c}, claim 5 compares case 2 with case 1; compensation reading “${reading}”. Thresholds for “about”, “far”, “barely” are in src/claims.rs.`;
    renderClaims(root, report, note);
    root.dataset.state = report ? 'ready' : 'pending';
    root.dataset.key = `${c}:${reading}`;
  }

  // ---------------------------------------------------------------- the worker's answers

  validated(msg: FromWorker & { type: 'validated' }): void {
    if (msg.report.errors.length > 0 && this.fromLink) {
      // A link whose config the core refuses: say why, then show the preset.
      showAlert([
        ...msg.report.errors.slice(0, 5).map((e) => `${e.path || 'config'}: ${e.message}.`),
        `Showing the preset “${PRESET_LABELS[this.state.preset] ?? this.state.preset}” instead.`,
      ]);
      const next = presetState(this.presets, this.state.preset);
      next.log = this.state.log;
      next.logEst = this.state.logEst;
      this.load(next, false);
      return;
    }
    this.controls.showReport(msg.report, this.loopIndex);
    const ids = this.runConfig().config.loops.map((l) => l.id);
    renderStability(byId('stability'), msg.stability.map((entry: StabilityEntry, k) => ({ id: ids[k] ?? `loop ${k + 1}`, entry })));
    if (msg.report.errors.length > 0) {
      this.setStatus('invalid', `The configuration has ${msg.report.errors.length} problem(s), marked beside the fields; the plots show the last valid run.`);
      this.editStarted = null;
    }
  }

  progressed(msg: FromWorker & { type: 'progress' }): void {
    this.progress.value = msg.totalSteps ? msg.stepsDone / msg.totalSteps : 0;
    this.statusText.textContent = `Running… t = ${msg.t.toFixed(1)} s of ${msg.tEnd} s`;
  }

  result(msg: RunResult): void {
    this.fromLink = false;
    this.lastResult = msg;
    const styles = this.stylesOf(msg.loops.map((l) => l.id));
    const loops: PlotLoop[] = msg.loops.map((d) => ({ id: d.id, style: styles.get(d.id)!, data: d }));
    this.plots.update(loops, this.state.log, this.state.logEst);
    this.anim?.setLoops(loops);
    renderMetrics(byId('metrics'), msg.metrics, styles);
    this.renderLegend(msg, styles);
    this.renderExports(msg);
    this.showClaims();
    // uPlot commits its drawing in a microtask; after the next frame's paint every panel is on
    // screen, and only then is the run reported finished (the tests and perf.mjs wait on it).
    requestAnimationFrame(() => setTimeout(() => {
      if (this.runner.current !== msg.gen) return; // superseded while drawing
      const latency = performance.now() - this.runAskedAt;
      const diverged = msg.metrics.filter((m) => m.status.state === 'diverged').map((m) => m.id);
      if (diverged.length) this.statusEl.dataset.diverged = diverged.join(',');
      else delete this.statusEl.dataset.diverged;
      this.setStatus('finished', `Finished: ${msg.loops.length} loop(s), ${msg.metrics[0]?.steps ?? 0} steps each, ${(msg.elapsedMs / 1000).toFixed(2)} s in the core${diverged.length ? `; diverged: ${diverged.join(', ')}` : ''}.`);
      this.statusEl.dataset.run = String(msg.gen);
      this.statusEl.dataset.latencyMs = latency.toFixed(1);
      this.statusEl.dataset.coreMs = msg.elapsedMs.toFixed(1);
      this.statusEl.dataset.workerMs = msg.wallMs.toFixed(1);
    }, 0));
  }

  failed(message: string, forRun: boolean): void {
    if (forRun) {
      this.setStatus('error', `Error: ${message}`);
      this.editStarted = null;
    } else {
      const root = byId('claims');
      root.dataset.state = 'error';
      root.append(h('p', { class: 'error' }, message));
    }
  }

  // ---------------------------------------------------------------- result parts

  private renderLegend(result: RunResult, styles: Map<string, LoopStyle>): void {
    const legend = byId('legend');
    clear(legend);
    const list = h('ul', {});
    list.append(h('li', {}, lineSample('#444444', [6, 4], 2), ' reference η_d'));
    for (const m of result.metrics) {
      const st = styles.get(m.id)!;
      list.append(h('li', {}, lineSample(st.color, st.dash, 3), ' ', h('code', {}, m.id), ` — ${m.observer} + ${m.controller}${m.compensation ? ` (${m.compensation})` : ''}`));
    }
    legend.append(list);
  }

  private renderExports(result: RunResult): void {
    const box = byId('export-csv');
    clear(box);
    for (const l of result.loops) {
      const b = h('button', { type: 'button', 'data-csv': l.id }, `CSV: ${l.id}`);
      b.addEventListener('click', () => downloadCsv(l));
      box.append(b);
    }
  }

  private syncToggles(): void {
    byId<HTMLInputElement>('log-toggle').checked = this.state.log;
    byId<HTMLInputElement>('log-est-toggle').checked = this.state.logEst;
  }

  private listen(): void {
    // Log toggles only redraw: the run is the same.
    for (const [id, key] of [['log-toggle', 'log'], ['log-est-toggle', 'logEst']] as const) {
      byId<HTMLInputElement>(id).addEventListener('change', (e) => {
        this.state[key] = (e.target as HTMLInputElement).checked;
        this.host.changed();
        const r = this.lastResult;
        if (r) {
          const styles = this.stylesOf(r.loops.map((l) => l.id));
          this.plots.update(r.loops.map((d) => ({ id: d.id, style: styles.get(d.id)!, data: d })), this.state.log, this.state.logEst);
        }
      });
    }
    byId('export-json').addEventListener('click', () => {
      const r = this.lastResult;
      if (!r) return;
      const units: Record<string, string> = {};
      const first = r.loops[0];
      if (first) first.names.forEach((n, i) => (units[n] = first.units[i]));
      downloadJson({
        generator: 'rov-sim playground', core_version: this.host.coreVersion(), link: location.href, preset: this.state.preset,
        scenario: r.scenario, metrics: r.metrics, units,
      });
    });
    document.addEventListener('click', (e) => {
      const b = (e.target as HTMLElement).closest<HTMLButtonElement>('button[data-png]');
      if (!b) return;
      const hd = this.plots.charts().find((c) => c.name === b.dataset.png);
      if (hd) void downloadPng(hd);
    });
    byId('controls').addEventListener('submit', (e) => e.preventDefault());
  }
}
