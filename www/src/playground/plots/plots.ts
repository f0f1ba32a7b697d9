// The four panels of the paper's Figs. 4 and 5, drawn with uPlot from the core's channels.
// Time plots share one cursor and one zoom; the x-y plot is a fixed, equal-aspect overview.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { h, clear } from '../../shared/dom';
import { fmt, REF_COLOR, REF_DASH } from '../../shared/format';
import type { Panel } from '../../shared/share';
import { LOG_FLOOR, MARKERS, axisSize, decadesOnly, logTicks } from './axes';
import { chartSpecs, col, padTo, type ChartSpec, type PlotLoop } from './specs';
import { drawXYMarkers, equalize, xyPath } from './xy';


export type { PlotLoop } from './specs';

export interface ChartHandle {
  name: string;
  title: string;
  panel: Panel;
  u: uPlot;
  series: { label: string; color: string; dash: number[] }[];
}

const SYNC = uPlot.sync('rov-t');

export class Plots {
  private handles = new Map<string, ChartHandle>();
  private keys = new Map<string, string>();
  private hosts = new Map<string, HTMLElement>();
  private syncing = false;
  private xy: { u: uPlot; loops: PlotLoop[]; idx: number } | null = null;
  private resize = new ResizeObserver((entries) => {
    for (const e of entries) {
      const name = (e.target as HTMLElement).dataset.chart;
      const hd = name ? this.handles.get(name) : undefined;
      if (hd) this.fit(hd.u, e.target as HTMLElement, name === 'traj-xy');
    }
  });

  constructor(private panels: Record<Panel, HTMLElement | null>, private embed: boolean) {}

  /** Draws (or redraws in place) every chart for a run. */
  update(loops: PlotLoop[], log: boolean, logEst: boolean): void {
    const specs = chartSpecs(loops, log, logEst);
    const seen = new Set<string>(['traj-xy']);
    this.drawXY(loops); // first: the paper's Fig. 4a is the x-y plane
    for (const spec of specs) {
      seen.add(spec.name);
      this.drawTime(spec, loops);
    }
    for (const [name, hd] of this.handles) {
      if (!seen.has(name)) {
        hd.u.destroy();
        this.handles.delete(name);
        this.keys.delete(name);
        this.hosts.get(name)?.closest('figure')?.remove();
        this.hosts.delete(name);
      }
    }
    const est = this.panels.estimation;
    if (est) {
      est.querySelector('.empty')?.remove();
      if (!loops.some((l) => col(l.data, 'taudhat_u'))) est.append(h('p', { class: 'empty' }, 'No loop being run has an observer, so there is no estimation error to show.'));
    }
  }

  charts(): ChartHandle[] {
    return [...this.handles.values()];
  }

  /** Moves every time cursor (and the x-y markers) to time t (s), e.g. from the scrubber. */
  setTime(t: number): void {
    for (const hd of this.handles.values()) {
      if (hd.name === 'traj-xy') continue;
      const u = hd.u;
      const left = u.valToPos(t, 'x');
      if (Number.isFinite(left)) u.setCursor({ left, top: u.bbox.height / devicePixelRatio / 2 }, false);
    }
    if (this.xy) {
      const t0 = this.xy.loops[0]?.data.channels[0];
      if (t0 && t0.length > 1) {
        const dt = t0[1] - t0[0];
        this.xy.idx = Math.max(0, Math.min(t0.length - 1, Math.round((t - t0[0]) / dt)));
        this.xy.u.redraw(false, false);
      }
    }
  }


  private host(spec: { name: string; panel: Panel; title: string }, aria: string): HTMLElement | null {
    const panel = this.panels[spec.panel];
    if (!panel) return null;
    let host = this.hosts.get(spec.name);
    if (!host) {
      const png = h('button', { type: 'button', class: 'small png', 'data-png': spec.name, 'aria-label': `download ${spec.title} as PNG` }, 'PNG');
      host = h('div', { class: 'host', 'data-chart': spec.name, role: 'img' });
      const fig = h('figure', { class: `chart chart-${spec.name}` }, h('figcaption', {}, h('span', {}, spec.title), png), host);
      panel.querySelector('.charts')?.append(fig);
      this.hosts.set(spec.name, host);
      this.resize.observe(host);
    }
    host.setAttribute('aria-label', aria);
    return host;
  }

  private drawTime(spec: ChartSpec, loops: PlotLoop[]): void {
    const aria = `${spec.title}, ${spec.yLabel} against t (s): ${spec.series.map((s) => `${s.label} ${s.dash.length ? 'dashed' : 'solid'}`).join(', ')}. Values are in the metrics table.`;
    const host = this.host(spec, aria);
    if (!host) return;
    // The longest loop's time axis; a diverged (shorter) loop is padded with gaps.
    let t: Float64Array = new Float64Array(0);
    for (const l of loops) if (l.data.channels[0].length > t.length) t = l.data.channels[0];
    const ys = spec.series.map((s) => padTo(s.values, t.length));
    const data = [t, ...ys] as uPlot.AlignedData;
    const key = JSON.stringify([spec.series.map((s) => [s.label, s.color, s.dash]), spec.log, spec.yLabel]);
    const old = this.handles.get(spec.name);
    if (old && this.keys.get(spec.name) === key) {
      old.u.setData(data);
      return;
    }
    old?.u.destroy();
    clear(host);
    const opts: uPlot.Options = {
      width: Math.max(this.embed ? 120 : 200, host.clientWidth),
      height: this.height(host, false),
      cursor: { sync: { key: SYNC.key }, drag: { x: true, y: false } },
      legend: { show: !this.embed, live: true, markers: MARKERS },
      scales: {
        x: { time: false },
        y: spec.log
          ? { distr: 3, log: 10, range: (_u, min, max) => uPlot.rangeLog(Math.max(min, LOG_FLOOR), Math.max(max, LOG_FLOOR * 10), 10, true) }
          : { range: (_u, min, max) => (min === max ? [min - 1, max + 1] : uPlot.rangeNum(min, max, 0.05, true)) },
      },
      axes: [
        { label: 't (s)', size: 40, labelSize: 16 },
        {
          label: spec.yLabel, size: axisSize, labelSize: 16,
          ...(spec.log ? { values: logTicks, grid: { filter: decadesOnly }, ticks: { filter: decadesOnly } } : {}),
        },
      ],
      series: [
        { label: 't (s)', value: (_u, v) => (v == null ? '—' : `${fmt(v)} s`) },
        ...spec.series.map((s) => ({
          label: s.label, stroke: s.color, width: s.width, dash: s.dash, spanGaps: false,
          points: { show: false },
          value: (_u: uPlot, v: number | null) => (v == null ? '—' : `${fmt(v)} ${spec.unit}`),
        })),
      ],
      hooks: {
        setScale: [(u, scaleKey) => {
          if (scaleKey !== 'x') return;
          const { min, max } = u.scales.x;
          if (min == null || max == null) return;
          host.dataset.xRange = `${min},${max}`; // the visible time span, for tests and readers
          if (this.syncing) return;
          this.syncing = true;
          try {
            for (const hd of this.handles.values()) {
              if (hd.u === u || hd.name === 'traj-xy') continue;
              const sx = hd.u.scales.x;
              if (sx.min !== min || sx.max !== max) hd.u.setScale('x', { min, max });
            }
          } finally {
            this.syncing = false;
          }
        }],
      },
    };
    const u = new uPlot(opts, data, host);
    this.handles.set(spec.name, { name: spec.name, title: spec.title, panel: spec.panel, u, series: spec.series.map((s) => ({ label: s.label, color: s.color, dash: s.dash })) });
    this.keys.set(spec.name, key);
    if (this.embed) this.fit(u, host, false);
  }

  private drawXY(loops: PlotLoop[]): void {
    const spec = { name: 'traj-xy', panel: 'trajectory' as Panel, title: 'x–y plane (top view)' };
    const host = this.host(spec, `Trajectories in the x-y plane, x (m) and y (m): reference dashed grey; ${loops.map((l) => `${l.id} ${l.style.dash.length ? 'dashed' : 'solid'}`).join(', ')}.`);
    if (!host) return;
    const ref = loops[0]?.data;
    const series: { label: string; color: string; dash: number[]; width: number; x: Float64Array; y: Float64Array }[] = [];
    if (ref) {
      const xd = col(ref, 'x_d');
      const yd = col(ref, 'y_d');
      if (xd && yd) series.push({ label: 'reference', color: REF_COLOR, dash: REF_DASH, width: 1.5, x: xd, y: yd });
    }
    for (const l of loops) {
      const x = col(l.data, 'x');
      const y = col(l.data, 'y');
      if (x && y) series.push({ label: l.id, color: l.style.color, dash: l.style.dash, width: 1.75, x, y });
    }
    // Equal aspect: one span for both axes, centred on the data.
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const s of series) {
      for (let i = 0; i < s.x.length; i++) {
        const a = s.x[i], b = s.y[i];
        if (Number.isFinite(a) && Number.isFinite(b)) {
          if (a < x0) x0 = a; if (a > x1) x1 = a;
          if (b < y0) y0 = b; if (b > y1) y1 = b;
        }
      }
    }
    if (!Number.isFinite(x0)) { x0 = -1; x1 = 1; y0 = -1; y1 = 1; }
    const half = Math.max(x1 - x0, y1 - y0, 1e-6) * 0.55;
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const data = [null, ...series.map((s) => [s.x, s.y])] as unknown as uPlot.AlignedData;
    this.handles.get(spec.name)?.u.destroy();
    clear(host);
    const opts: uPlot.Options = {
      mode: 2,
      width: Math.max(this.embed ? 120 : 200, host.clientWidth),
      height: this.height(host, true),
      cursor: { show: false, drag: { x: false, y: false } },
      legend: { show: !this.embed, live: false, markers: MARKERS },
      // Equal aspect whatever the plot's shape: the spans follow the plotting area (equalize).
      scales: {
        x: { time: false, auto: false, min: cx - half, max: cx + half, range: (_u, min, max) => [min, max] },
        y: { auto: false, min: cy - half, max: cy + half, range: (_u, min, max) => [min, max] },
      },
      axes: [
        { label: 'x (m)', size: 40, labelSize: 16 },
        { label: 'y (m)', size: axisSize, labelSize: 16 },
      ],
      series: [
        {},
        ...series.map((s) => ({
          label: s.label, stroke: s.color, width: s.width, dash: s.dash,
          facets: [{ scale: 'x', auto: false }, { scale: 'y', auto: false }],
          paths: xyPath, points: { show: false },
        })),
      ],
      hooks: {
        draw: [(u) => this.xy && drawXYMarkers(u, this.xy.loops, this.xy.idx)],
        ready: [(u) => equalize(u, cx, cy, half)],
        setSize: [(u) => equalize(u, cx, cy, half)],
      },
    };
    const u = new uPlot(opts, data, host);
    this.xy = { u, loops, idx: this.xy?.idx ?? -1 };
    this.handles.set(spec.name, { name: spec.name, title: spec.title, panel: spec.panel, u, series: series.map((s) => ({ label: s.label, color: s.color, dash: s.dash })) });
    this.keys.set(spec.name, 'xy');
    if (this.embed) this.fit(u, host, true);
  }


  private height(host: HTMLElement, square: boolean): number {
    if (this.embed) return Math.max(80, square ? Math.min(host.clientHeight, host.clientWidth) : host.clientHeight);
    if (square) return Math.max(220, Math.min(host.clientWidth, 420));
    return host.clientWidth < 500 ? 180 : 210;
  }

  private fit(u: uPlot, host: HTMLElement, square: boolean): void {
    const width = Math.max(this.embed ? 120 : 200, host.clientWidth);
    const height = this.height(host, square);
    if (Math.abs(u.width - width) > 1 || Math.abs(u.height - height) > 1) u.setSize({ width, height });
  }
}
