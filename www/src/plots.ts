// The four panels of the paper's Figs. 4 and 5, drawn with uPlot from the core's channels.
// Time plots share one cursor and one zoom; the x-y plot is a fixed, equal-aspect overview.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { LoopData } from './protocol';
import { h, clear } from './dom';
import { fmt, REF_COLOR, REF_DASH, type LoopStyle } from './format';
import type { Panel } from './share';

export interface PlotLoop {
  id: string;
  style: LoopStyle;
  data: LoopData;
}

interface SeriesSpec {
  label: string;
  color: string;
  dash: number[];
  width: number;
  values: ArrayLike<number | null>;
}

interface ChartSpec {
  name: string;
  panel: Panel;
  title: string;
  yLabel: string;
  unit: string;
  log: boolean;
  series: SeriesSpec[];
}

export interface ChartHandle {
  name: string;
  title: string;
  panel: Panel;
  u: uPlot;
  series: { label: string; color: string; dash: number[] }[];
}

const SYNC = uPlot.sync('rov-t');
const LOG_FLOOR = 1e-8; // |e| below this is drawn at the floor: a log axis cannot show 0

const DOFS = [
  { k: 'u', name: 'surge', unit: 'N' },
  { k: 'v', name: 'sway', unit: 'N' },
  { k: 'r', name: 'yaw', unit: 'N·m' },
];
const POSE = [
  { ch: 'x', ref: 'x_d', err: 'e_x', sym: 'x', unit: 'm' },
  { ch: 'y', ref: 'y_d', err: 'e_y', sym: 'y', unit: 'm' },
  { ch: 'psi', ref: 'psi_d', err: 'e_psi', sym: 'ψ', unit: 'rad' },
];

const col = (d: LoopData, name: string): Float64Array | undefined => {
  const i = d.names.indexOf(name);
  return i < 0 ? undefined : d.channels[i];
};

// Each axis is as wide as its longest tick label, so small values like 2.4e-3 never clip.
function axisSize(self: uPlot, values: string[] | null, axisIdx: number, cycleNum: number): number {
  const axis = self.axes[axisIdx] as uPlot.Axis & { _size?: number };
  if (cycleNum > 1 && axis._size) return axis._size;
  let size = 10 + 8;
  const longest = (values ?? []).reduce((a, v) => (v.length > a.length ? v : a), '');
  if (longest) {
    self.ctx.font = '12px system-ui, sans-serif';
    size += self.ctx.measureText(longest).width / devicePixelRatio;
  }
  return Math.ceil(size) + 22;
}

// Legend markers drawn as a short line in the series' own style (solid, dashed or dotted).
const MARKERS: uPlot.Legend.Markers = {
  width: 3,
  dash: (u, i) => {
    const d = u.series[i].dash;
    return !d || d.length === 0 ? 'solid' : d[0] <= 3 ? 'dotted' : 'dashed';
  },
};

const isDecade = (v: number): boolean => Math.abs(Math.log10(v) - Math.round(Math.log10(v))) < 1e-6;

// Log axes: label decades only, and every 2nd or 3rd one when the plot is short, so labels
// never overlap; grid lines on decades only (uPlot's minor 2…9 lines would fill the plot).
const logTicks = (u: uPlot, splits: number[]): string[] => {
  const decades = splits.filter(isDecade);
  const room = Math.max(1, u.bbox.height / devicePixelRatio / 14);
  const step = Math.max(1, Math.ceil(decades.length / room));
  return splits.map((v) => {
    if (!isDecade(v)) return '';
    const e = Math.round(Math.log10(v));
    return e % step === 0 ? `1e${e}` : '';
  });
};
const decadesOnly = (_u: uPlot, splits: number[]): (number | null)[] => splits.map((v) => (isDecade(v) ? v : null));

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
    const specs = this.specs(loops, log, logEst);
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

  private specs(loops: PlotLoop[], log: boolean, logEst: boolean): ChartSpec[] {
    const out: ChartSpec[] = [];
    const ref = loops[0]?.data;
    POSE.forEach((p) => {
      const series: SeriesSpec[] = [];
      const r = ref && col(ref, p.ref);
      if (r) series.push({ label: 'reference', color: REF_COLOR, dash: REF_DASH, width: 1.5, values: r });
      for (const l of loops) series.push(this.loopSeries(l, col(l.data, p.ch)));
      out.push({ name: `traj-${p.ch}`, panel: 'trajectory', title: `${p.sym} against time`, yLabel: `${p.sym} (${p.unit})`, unit: p.unit, log: false, series });
    });
    DOFS.forEach((d) => {
      const series: SeriesSpec[] = [];
      for (const l of loops) {
        const td = col(l.data, `taud_${d.k}`);
        const th = col(l.data, `taudhat_${d.k}`);
        if (!td || !th) continue;
        const e = new Float64Array(td.length);
        for (let i = 0; i < td.length; i++) e[i] = logEst ? Math.max(Math.abs(td[i] - th[i]), LOG_FLOOR) : td[i] - th[i];
        series.push(this.loopSeries(l, e));
      }
      if (series.length) {
        out.push({
          name: `est-${d.k}`, panel: 'estimation', title: `${d.name} estimation error`,
          yLabel: logEst ? `|τ_d − τ̂_d| ${d.name} (${d.unit}, log)` : `τ_d − τ̂_d ${d.name} (${d.unit})`, unit: d.unit, log: logEst, series,
        });
      }
    });
    POSE.forEach((p) => {
      const series = loops.map((l) => {
        const e = col(l.data, p.err);
        if (!e || !log) return this.loopSeries(l, e);
        const a: (number | null)[] = new Array(e.length);
        for (let i = 0; i < e.length; i++) a[i] = Number.isFinite(e[i]) ? Math.max(Math.abs(e[i]), LOG_FLOOR) : null;
        return this.loopSeries(l, a);
      });
      out.push({
        name: `err-${p.ch}`, panel: 'tracking', title: `${p.sym} tracking error`,
        yLabel: log ? `|${p.sym} − ${p.sym}_d| (${p.unit}, log)` : `${p.sym} − ${p.sym}_d (${p.unit})`, unit: p.unit, log, series,
      });
    });
    DOFS.forEach((d) => {
      out.push({ name: `tau-${d.k}`, panel: 'inputs', title: `control input τ_${d.k}`, yLabel: `τ_${d.k} (${d.unit})`, unit: d.unit, log: false, series: loops.map((l) => this.loopSeries(l, col(l.data, `tau_${d.k}`))) });
    });
    return out;
  }

  private loopSeries(l: PlotLoop, values: ArrayLike<number | null> | undefined): SeriesSpec {
    return { label: l.id, color: l.style.color, dash: l.style.dash, width: 1.75, values: values ?? [] };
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
    const path: uPlot.Series.PathBuilder = (u, si) => {
      const [xs, ys] = (u.data as unknown as [Float64Array, Float64Array][])[si];
      const p = new Path2D();
      let pen = false;
      let lx = NaN, ly = NaN;
      for (let i = 0; i < xs.length; i++) {
        if (!Number.isFinite(xs[i]) || !Number.isFinite(ys[i])) { pen = false; continue; }
        const px = u.valToPos(xs[i], 'x', true);
        const py = u.valToPos(ys[i], 'y', true);
        // Skip sub-pixel moves: 10⁴ points per loop collapse to what can be seen.
        if (pen && Math.abs(px - lx) < 0.5 && Math.abs(py - ly) < 0.5 && i < xs.length - 1) continue;
        if (pen) p.lineTo(px, py); else p.moveTo(px, py);
        pen = true; lx = px; ly = py;
      }
      return { stroke: p, fill: null, clip: null };
    };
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
          paths: path, points: { show: false },
        })),
      ],
      hooks: {
        draw: [(u) => this.drawMarkers(u)],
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

  // The scrubber's time on the x-y plot: a dot per loop.
  private drawMarkers(u: uPlot): void {
    if (!this.xy || this.xy.idx < 0) return;
    const ctx = u.ctx;
    const i = this.xy.idx;
    ctx.save();
    for (const l of this.xy.loops) {
      const x = col(l.data, 'x'), y = col(l.data, 'y');
      if (!x || !y || i >= x.length) continue;
      ctx.beginPath();
      ctx.arc(u.valToPos(x[i], 'x', true), u.valToPos(y[i], 'y', true), 5 * devicePixelRatio, 0, 2 * Math.PI);
      ctx.fillStyle = l.style.color;
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 1.5 * devicePixelRatio;
      ctx.fill();
      ctx.stroke();
    }
    ctx.restore();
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

// Sets the x-y spans so one metre is as long on both axes. Changing the spans can change the
// tick labels and so the plot's size, which calls this again: converge, don't recurse.
let equalizing = false;
function equalize(u: uPlot, cx: number, cy: number, half: number): void {
  if (equalizing) return;
  const w = Math.max(1, u.bbox.width), hgt = Math.max(1, u.bbox.height);
  const hx = half * Math.max(1, w / hgt), hy = half * Math.max(1, hgt / w);
  const near = (a: number | undefined, b: number) => a !== undefined && Math.abs(a - b) < half * 1e-3;
  if (near(u.scales.x.min, cx - hx) && near(u.scales.x.max, cx + hx) && near(u.scales.y.min, cy - hy) && near(u.scales.y.max, cy + hy)) return;
  equalizing = true;
  try {
    u.batch(() => {
      u.setScale('x', { min: cx - hx, max: cx + hx });
      u.setScale('y', { min: cy - hy, max: cy + hy });
    });
  } finally {
    equalizing = false;
  }
}

function padTo(values: ArrayLike<number | null>, n: number): ArrayLike<number | null> {
  if (values.length === n) return values;
  const out: (number | null)[] = new Array(n).fill(null);
  for (let i = 0; i < Math.min(n, values.length); i++) out[i] = values[i];
  return out;
}
