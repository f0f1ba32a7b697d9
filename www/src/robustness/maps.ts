// The maps of a robustness run: one heatmap per loop with its caption, range line, hover
// tooltip and keyboard readout, and the key that says how to read them. Every value shown is a
// row of the core's sweep (`SweepRow.metrics`), never recomputed here; with N seeds per cell,
// a cell shows the median of its runs' metric, or their share within the band (montecarlo.ts).
import type { SweepRow, SweepSpec } from '../../pkg/rov_sim.js';
import type { SweepInfo } from '../core/sweep-protocol';
import { clear, h, lineSample, nextId } from '../shared/dom';
import { fmt, loopStyle } from '../shared/format';
import { CONTROLLER_LABEL, OBSERVER_LABEL } from '../shared/params';
import { lutCanvas, makeScale, type Scale } from './colormap';
import { Heatmap, drawCell, type CellState } from './heatmap';
import { short } from './map-form';
import {
  METRICS,
  SHARE,
  columnOf,
  metricGroup,
  metricName,
  metricUnit,
  unitText,
  type MetricGroup,
} from './map-params';
import type { MapSettings } from './map-settings';
import { cellRuns, cellStat, sortedValues, quantile } from './montecarlo';

export interface MapRun {
  spec: SweepSpec;
  loops: string[];
  info: SweepInfo | null;
  rows: (SweepRow[] | null)[];
  csv: (string | null)[];
  done: number;
  t0: number;
  wallMs: number | null;
  workers: number;
  /** The map's own axes (the seed axis of N seeds per cell is not one). */
  axes: { label: string; unit: string }[];
  /** Seeds per cell: N > 1 runs each cell N times, the sweep's last axis being `seed`. */
  seeds: number;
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

export class MapSet {
  private maps: MapView[] = [];
  private run: MapRun | null = null;
  private settings: MapSettings | null = null;

  constructor(
    private mapsEl: HTMLElement,
    keyEl: HTMLElement,
    private onOpen: (i: number) => void,
  ) {
    renderKey(keyEl);
  }

  /** One heatmap per loop of a run that just got its grid. */
  setup(run: MapRun): void {
    this.run = run;
    clear(this.mapsEl);
    const baseLoops = run.spec.base.loops;
    this.maps = run.loops.map((id) => {
      const i = baseLoops.findIndex((l) => l.id === id);
      const l = baseLoops[i];
      const st = loopStyle(i);
      const readout = h(
        'p',
        { class: 'map-readout', id: nextId('mro'), 'aria-live': 'polite' },
        'Hover a cell, or focus the map and use the arrow keys; click or Enter opens the point in the Playground.',
      );
      const tip = h('div', { class: 'map-tip', role: 'tooltip', id: nextId('mtip'), hidden: true });
      const mapHost = h('div', { class: 'map-host' });
      const range = h('p', { class: 'map-range' });
      const fig = h(
        'figure',
        { class: 'map', 'data-loop': id },
        h(
          'figcaption',
          {},
          lineSample(st.color, st.dash, 3),
          ' ',
          h('code', {}, id),
          ` — ${short(OBSERVER_LABEL[l.observer.type])} + ${short(CONTROLLER_LABEL[l.controller.type])}`,
        ),
        mapHost,
        range,
        readout,
      );
      const hm = new Heatmap(mapHost, `heat map of ${id}`, {
        active: (p) => this.showPoint(view, p),
        open: (c) => this.onOpen(c * run.seeds),
      });
      hm.canvas.setAttribute('aria-describedby', readout.id);
      mapHost.append(tip);
      const view: MapView = { id, hm, fig, host: mapHost, tip, range, readout };
      this.mapsEl.append(fig);
      return view;
    });
  }

  /** Draws every map of `run` as `settings` say (metric or share within the band, DOF, colour scale). */
  draw(run: MapRun, settings: MapSettings): void {
    if (run !== this.run || !run.info) return;
    this.settings = settings;
    const v = viewOf(run, settings);
    const perLoop = this.maps.map((m) => tally(v, m.id));
    const shared =
      settings.scale === 'shared'
        ? makeScale(
            perLoop.flatMap((p) => p.values),
            v.log,
          )
        : null;
    const [xs, ys = []] = run.info.axisValues.slice(0, run.axes.length);
    const [ax, ay] = run.axes;
    this.maps.forEach((m, k) => {
      const p = perLoop[k];
      const scale: Scale | null = v.fixed ?? (settings.scale === 'shared' ? shared : p.own);
      m.hm.set({
        xs,
        ys,
        xTitle: axisTitle(ax),
        yTitle: ay ? axisTitle(ay) : '',
        barTitle: `${v.name} (${unitText(v.unit)})`,
        state: (i) => v.at(m.id, i).state,
        value: (i) => v.at(m.id, i).value,
        scale,
      });
      m.range.textContent = rangeText(run, v, p, scale, settings);
      m.hm.canvas.setAttribute(
        'aria-label',
        `heat map of ${m.id}: ${v.name} over ${run.axes.map((a) => a.label).join(' and ')}; arrow keys move between cells, Enter opens the cell in the Playground`,
      );
      Object.assign(m.fig.dataset, {
        lo: p.own ? String(p.own.lo) : '',
        hi: p.own ? String(p.own.hi) : '',
        diverged: String(p.diverged),
        missing: String(p.missing),
        pending: String(p.pending),
        scaleLo: scale ? String(scale.lo) : '',
        scaleHi: scale ? String(scale.hi) : '',
        scaleLog: scale ? String(scale.log) : '',
      });
    });
  }

  /** The readout of cell `i` of loop `id`'s map (a grid point, or with seeds the cell's runs). */
  describe(id: string, i: number): string {
    const run = this.run;
    const settings = this.settings;
    if (!run?.info || !settings) return '';
    if (run.seeds > 1 || settings.metric === SHARE) return describeCell(run, settings, id, i).join('\n');
    const g = metricGroup(settings.metric);
    const col = run.info.columns.indexOf(columnOf(g, settings.dof));
    const unit = metricUnit(g, settings.dof);
    const c = cell(run, i, id, col);
    const lines = [`${id}, grid index ${i} of ${run.info.size} points: ${where(run, i)}`];
    const name = metricName(g, settings.dof);
    if (c.state === 'pending') lines.push(`${name}: not computed yet`);
    else if (c.value !== null)
      lines.push(`${name} = ${fmt(c.value)} ${unit}${c.state === 'diverged' ? ' (until the divergence)' : ''}`);
    else lines.push(`${name}: no value (${g.missing})`);
    const s = c.row?.status as { state: string; t?: number; cause?: string } | undefined;
    if (s)
      lines.push(
        s.state === 'diverged'
          ? `status: diverged at t = ${fmt(s.t)} s (${s.cause ?? 'cause not given'})`
          : `status: ${s.state}`,
      );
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
}

function cell(
  run: MapRun,
  i: number,
  id: string,
  col: number,
): { state: CellState; value: number | null; row: SweepRow | null } {
  const row = run.rows[i]?.find((r) => r.loop_id === id) ?? null;
  if (!row) return { state: 'pending', value: null, row };
  const v = col >= 0 ? row.metrics[col] : null;
  const value = typeof v === 'number' && Number.isFinite(v) ? v : null;
  if (row.status.state === 'diverged') return { state: 'diverged', value, row };
  return { state: value === null ? 'missing' : 'value', value, row };
}

type Cell = { state: CellState; value: number | null; row: SweepRow | null };

/** What the maps show: the metric per point, or with seeds per cell a statistic of each cell's runs. */
interface View {
  g: MetricGroup;
  name: string;
  unit: string;
  log: boolean;
  /** The share's scale, the same for every map: 0–100 %. */
  fixed: Scale | null;
  cells: number;
  at(id: string, i: number): Cell;
}

function viewOf(run: MapRun, s: MapSettings): View {
  const info = run.info as SweepInfo;
  const g = metricGroup(s.metric);
  const col = info.columns.indexOf(columnOf(g, s.dof));
  const n = run.seeds;
  const share = s.metric === SHARE;
  const metric = metricName(g, s.dof);
  return {
    g,
    name: share ? `runs within the band, of ${n} seed(s)` : n > 1 ? `median of ${metric}` : metric,
    unit: metricUnit(g, s.dof),
    log: s.color === 'log' && !share,
    fixed: share ? { lo: 0, hi: 100, log: false } : null,
    cells: info.size / n,
    at: n > 1 || share ? (id, c) => seedsCell(run, c, id, col, s) : (id, i) => cell(run, i, id, col),
  };
}

/** Cell `c` of a map with seeds: pending until all its runs are in; diverged when all did. */
function seedsCell(run: MapRun, c: number, id: string, col: number, s: MapSettings): Cell {
  const cr = cellRuns(run, c, id, s.band);
  if (!cr) return { state: 'pending', value: null, row: null };
  const value = cellStat(cr, col, s.metric === SHARE);
  if (value !== null) return { state: 'value', value, row: null };
  return { state: cr.finished.length ? 'missing' : 'diverged', value, row: null };
}

interface Tally {
  values: number[];
  diverged: number;
  missing: number;
  pending: number;
  own: Scale | null;
}

function tally(v: View, id: string): Tally {
  const t: Tally = { values: [], diverged: 0, missing: 0, pending: 0, own: null };
  for (let i = 0; i < v.cells; i++) {
    const c = v.at(id, i);
    if (c.state === 'value') t.values.push(c.value!);
    else t[c.state]++;
  }
  t.own = makeScale(t.values, v.log);
  return t;
}

function rangeText(run: MapRun, v: View, p: Tally, scale: Scale | null, s: MapSettings): string {
  const parts: string[] = [];
  if (p.own) {
    const ratio = p.own.lo > 0 && !v.fixed ? ` (×${fmt(p.own.hi / p.own.lo, 3)})` : '';
    const what = run.seeds > 1 ? 'cell(s)' : 'point(s)';
    parts.push(`This loop: ${fmt(p.own.lo)} to ${fmt(p.own.hi)} ${v.unit}${ratio} over ${p.values.length} ${what}.`);
  } else parts.push(p.pending === v.cells ? 'Not computed yet.' : `No value at any point: ${v.g.missing}.`);
  if (scale) {
    const whose = v.fixed ? 'fixed' : s.scale === 'shared' ? 'shared by all maps' : 'this map’s own';
    parts.push(
      `Colour (${whose}, ${scale.log ? 'log' : 'linear'}${v.log && !scale.log ? ', as some values are ≤ 0' : ''}): ${fmt(scale.lo)} ${v.unit} dark purple to ${fmt(scale.hi)} ${v.unit} yellow.`,
    );
  }
  parts.push(
    `${p.diverged} diverged, ${p.missing} without a value${p.pending ? `, ${p.pending} not computed yet` : ''}.`,
  );
  return parts.join(' ');
}

/**
 * The readout of cell `c` of a map with seeds (or of the share): its runs' share within the
 * band, and the median, p5 and p95 over the runs that finished of the metric shown (with the
 * share, of the steady-state |e| the band judges).
 */
function describeCell(run: MapRun, s: MapSettings, id: string, c: number): string[] {
  const info = run.info as SweepInfo;
  const n = run.seeds;
  const seeds = info.axisValues[info.axisValues.length - 1];
  const lines = [
    `${id}, cell ${c} of ${info.size / n}${n > 1 ? `, seeds ${seeds[0]}–${seeds[n - 1]}` : ''}: ${where(run, c * n)}`,
  ];
  const cr = cellRuns(run, c, id, s.band);
  if (!cr) return [...lines, 'not computed yet'];
  lines.push(
    `within the band |e| ≤ ${s.band[0]} m, ${s.band[1]} m, ${s.band[2]} rad: ${fmt((100 * cr.within) / n)} % of ${n} runs, ${n - cr.finished.length} diverged`,
  );
  const stats = (g: MetricGroup, dof: number) => {
    const v = sortedValues(cr.finished, info.columns.indexOf(columnOf(g, dof)));
    const q = (p: number) => `${fmt(quantile(v, p))} ${metricUnit(g, dof)}`;
    const what = v.length
      ? `median ${q(0.5)}, p5 ${q(0.05)}, p95 ${q(0.95)} (${v.length} finished runs)`
      : `no value (${g.missing})`;
    lines.push(`${metricName(g, dof)}: ${what}`);
  };
  if (s.metric !== SHARE) stats(metricGroup(s.metric), s.dof);
  else for (const d of [0, 1, 2]) stats(METRICS[0], d);
  lines.push(`Click or press Enter to open ${n > 1 ? `seed ${seeds[0]}` : 'it'} in the Playground.`);
  return lines;
}

/** The map's axis values at point `i`, with their names and units. */
function where(run: MapRun, i: number): string {
  const v = pointValues(run, i);
  return run.axes.map((a, k) => `${a.label} = ${fmtWithUnit(v[k], a.unit)}`).join(', ');
}

function pointValues(run: MapRun, i: number): number[] {
  const axes = run.info?.axisValues ?? [];
  const out: number[] = [];
  let rest = i;
  for (let k = axes.length - 1; k >= 0; k--) {
    out[k] = axes[k][rest % axes[k].length];
    rest = Math.floor(rest / axes[k].length);
  }
  return out;
}

function renderKey(keyEl: HTMLElement): void {
  const swatch = (st: CellState) => {
    const c = h('canvas', { class: 'swatch', width: 36, height: 36, 'aria-hidden': 'true' });
    const ctx = c.getContext('2d');
    if (ctx) drawCell(ctx, st, null, 0, 0, 36, 36, 2);
    return c;
  };
  clear(keyEl);
  keyEl.append(
    h(
      'ul',
      {},
      h('li', {}, ramp(), ' colour: the metric, viridis (colour-blind safe), dark purple = low, yellow = high'),
      h('li', {}, swatch('diverged'), ' ✕ diverged (left the divergence bound; hover for the time)'),
      h('li', {}, swatch('missing'), ' hatched: finished, but the metric has no value there'),
      h('li', {}, swatch('pending'), ' plain grey: not computed (yet)'),
    ),
  );
}

function ramp(): HTMLCanvasElement {
  const c = h('canvas', { class: 'ramp', width: 256, height: 1, 'aria-hidden': 'true' });
  c.getContext('2d')?.drawImage(lutCanvas(), 0, 0);
  return c;
}

const axisTitle = (a: { label: string; unit: string }): string =>
  `${a.label} (${a.unit === '?' ? 'unit of the config field' : unitText(a.unit)})`;

const fmtWithUnit = (v: number, unit: string): string => (unit === '' || unit === '?' ? fmt(v) : `${fmt(v)} ${unit}`);

export function fmtDuration(s: number): string {
  if (!Number.isFinite(s)) return '…';
  if (s < 60) return `${s.toFixed(s < 10 ? 1 : 0)} s`;
  const m = Math.floor(s / 60);
  return `${m} min ${Math.round(s - 60 * m)} s`;
}
