// One plot against time (uPlot): the run's series decimated to the plot's pixel columns (with
// the ghost run's on the same columns), the time span and y range set from outside (shared
// zoom, per-plot y zoom), a vertical cursor at the shared cursor time, and legend values read
// from the full-resolution samples at that time, not from the decimated points.
import uPlot from 'uplot';
import { fmt, theme } from '../../shared/format';
import { LOG_FLOOR, MARKERS, axisSize, decadesOnly, logTicks } from './axes';
import { Decimator, columnXs, extent, valueAt } from './decimate';
import { transformOf, type ChartSpec, type SeriesDef } from './specs';
import { envelope, paintBands, type BandDef } from './band-paint';

export interface ChartEnv {
  embed: boolean;
  /** The plot's height for a host of this width. */
  height(host: HTMLElement): number;
  /** The pointer moved over this plot to time t (null: left it). */
  cursor(chart: TimeChart, t: number | null): void;
  /** The shared cursor time (s), or null. */
  cursorTime(): number | null;
}

const GHOST_ALPHA = 0.38;

export class TimeChart {
  u: uPlot | null = null;
  /** Every series drawn, the ghost's after the run's (readouts and exports use them all). */
  defs: SeriesDef[] = [];
  private main: SeriesDef[] = [];
  private ghosts: SeriesDef[] = [];
  private xs: Float64Array = new Float64Array(0);
  private ys: (number | null)[][] = [];
  private ghostYs: (number | null)[][] = [];
  /**
   * Each series' decimation, by its sample array: when a run finishes, the run before it
   * becomes the faint one behind, and its columns are reused as they are, not recomputed.
   */
  private decs = new Map<ArrayLike<number>, Decimator>();
  private xsKey = '';
  /** The y range set by zooming this plot, or null (fit the data). */
  yZoom: [number, number] | null = null;
  /** The y range drawn last. */
  shownY: [number, number] = [0, 1];
  private key = '';
  private silent = false;
  /** A band behind the run's lines (percentiles over seeds), or none. */
  bands: BandDef[] = [];

  constructor(
    public spec: ChartSpec,
    readonly host: HTMLElement,
    private env: ChartEnv,
  ) {}

  private get f(): (v: number) => number {
    return transformOf(this.spec);
  }

  /**
   * Draws `defs` over the time span `x`. The run's series are uPlot's (rebuilt only when they
   * change: a run keeps its series from start to end); a ghost run is painted under them in
   * uPlot's drawClear hook, on the same columns, so it never changes the chart's series.
   */
  draw(defs: SeriesDef[], x: [number, number], bands: BandDef[] = []): void {
    this.bands = bands;
    this.host.dataset.bands = String(bands.length);
    this.defs = defs;
    this.main = defs.filter((d) => !d.ghost);
    this.ghosts = defs.filter((d) => d.ghost);
    const key = JSON.stringify([
      this.main.map((d) => [d.label, d.color, d.dash, d.width]),
      this.spec.log,
      this.spec.yLabel,
      theme().dark,
    ]);
    if (!this.u || key !== this.key) this.build(key);
    const u = this.u!;
    const cols = {
      x0: x[0],
      x1: x[1] > x[0] ? x[1] : x[0] + 1,
      n: Math.max(16, Math.round(u.bbox.width || this.host.clientWidth)),
    };
    const xsKey = `${cols.x0},${cols.x1},${cols.n}`;
    if (xsKey !== this.xsKey) {
      this.xs = columnXs(cols);
      this.xsKey = xsKey;
    }
    const f = this.f;
    const decs = new Map<ArrayLike<number>, Decimator>();
    const fill = (list: SeriesDef[], bufs: (number | null)[][]) => {
      bufs.length = list.length;
      for (const [k, d] of list.entries()) {
        const dec = decs.get(d.source.y) ?? this.decs.get(d.source.y) ?? new Decimator();
        decs.set(d.source.y, dec);
        bufs[k] = dec.update(d.source, cols, f);
      }
      return bufs;
    };
    const ys = fill(this.main, this.ys);
    fill(this.ghosts, this.ghostYs);
    this.decs = decs;
    const edges = this.bands.flatMap((b) => envelope(b, cols.x0, cols.x1, cols.n, this.spec.log));
    const y = this.yZoom ?? this.autoRange([...ys, ...this.ghostYs, ...edges]);
    this.shownY = y;
    u.batch(() => {
      u.setData([this.xs, ...ys] as unknown as uPlot.AlignedData, false);
      u.setScale('x', { min: cols.x0, max: cols.x1 });
      u.setScale('y', { min: y[0], max: y[1] });
    });
    this.host.dataset.xRange = `${cols.x0},${cols.x1}`; // the visible time span, for tests and readers
    this.host.dataset.yRange = `${y[0]},${y[1]}`;
    this.host.dataset.ghosts = String(this.ghosts.length);
    const t = this.env.cursorTime();
    if (t !== null) this.showCursor(t);
  }

  // The ghost run: faint lines under the run's own, clipped to the plotting area.
  private paintGhosts(u: uPlot): void {
    if (!Number.isFinite(u.scales.x.min ?? NaN)) return;
    if (this.ghosts.length === 0 && this.bands.length === 0) return;
    const ctx = u.ctx;
    const dpr = devicePixelRatio || 1;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    ctx.globalAlpha = GHOST_ALPHA;
    ctx.lineJoin = 'round';
    // Value → canvas pixel by hand (valToPos per point is slow): linear in t, linear or log in y.
    const sx = u.scales.x,
      sy = u.scales.y;
    const x0 = sx.min ?? 0,
      x1 = sx.max ?? 1;
    const log = this.spec.log;
    const ty = (v: number) => (log ? Math.log10(v) : v);
    const y0 = ty(sy.min ?? 0),
      y1 = ty(sy.max ?? 1);
    const X = (v: number) => left + ((v - x0) / (x1 - x0)) * width;
    const Y = (v: number) => top + height - ((ty(v) - y0) / (y1 - y0)) * height;
    if (this.bands.length > 0) {
      ctx.globalAlpha = 1;
      paintBands(ctx, this.bands, { x0, x1, n: Math.max(16, Math.round(width / dpr)) }, log, X, Y);
      ctx.globalAlpha = GHOST_ALPHA;
    }
    this.ghosts.forEach((d, k) => {
      const ys = this.ghostYs[k] ?? [];
      ctx.strokeStyle = d.color;
      ctx.lineWidth = d.width * dpr;
      ctx.setLineDash(d.dash.map((v) => v * dpr));
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < ys.length; i++) {
        const v = ys[i];
        if (v === null) continue; // the line spans columns without a sample, as the run's do
        const px = X(this.xs[i]),
          py = Y(v);
        if (pen) ctx.lineTo(px, py);
        else ctx.moveTo(px, py);
        pen = true;
      }
      ctx.stroke();
    });
    ctx.restore();
  }

  /** The y range that fits the decimated values (and stays put while they are all equal). */
  private autoRange(ys: ArrayLike<number | null>[]): [number, number] {
    let r: [number, number] | null = null;
    for (const y of ys) r = extent(y, r);
    if (this.spec.log) {
      const lo = Math.max(r?.[0] ?? LOG_FLOOR, LOG_FLOOR),
        hi = Math.max(r?.[1] ?? 1, lo * 10);
      const [a, b] = uPlot.rangeLog(lo, hi, 10, true);
      return [a ?? lo, b ?? hi];
    }
    if (!r) return [-1, 1];
    if (r[0] === r[1]) return [r[0] - 1, r[1] + 1];
    const [a, b] = uPlot.rangeNum(r[0], r[1], 0.05, true);
    return [a ?? r[0], b ?? r[1]];
  }

  /** The exact value of series `k` at time t (full-resolution samples), or null. */
  valueAt(k: number, t: number): number | null {
    const d = this.defs[k];
    return d ? valueAt(d.source, t, this.f) : null;
  }

  /** Moves this plot's cursor line to time t (from another plot, the scrubber or the keyboard). */
  showCursor(t: number): void {
    const u = this.u;
    if (!u) return;
    const left = u.valToPos(t, 'x');
    if (!Number.isFinite(left)) return;
    this.silent = true;
    try {
      u.setCursor({ left, top: u.bbox.height / devicePixelRatio / 2 }, false);
      // uPlot redraws a legend only when the cursor changes data index: the time changed anyway.
      u.setLegend({ idx: u.cursor.idx ?? 0 }, false);
    } finally {
      this.silent = false;
    }
  }

  setSize(width: number, height: number): void {
    const u = this.u;
    if (u && (Math.abs(u.width - width) > 1 || Math.abs(u.height - height) > 1)) u.setSize({ width, height });
  }

  destroy(): void {
    this.u?.destroy();
    this.u = null;
  }

  private build(key: string): void {
    this.u?.destroy();
    this.host.replaceChildren();
    this.key = key;
    const opts: uPlot.Options = {
      width: Math.max(this.env.embed ? 120 : 200, this.host.clientWidth),
      height: this.env.height(this.host),
      cursor: {
        y: false,
        drag: { x: false, y: false, setScale: false },
        points: { show: false },
        bind: { dblclick: () => null },
      },
      select: { show: true, left: 0, top: 0, width: 0, height: 0 },
      legend: { show: !this.env.embed, live: true, markers: MARKERS },
      scales: {
        x: { time: false, auto: false, range: (_u, min, max) => [min, max] },
        y: this.spec.log
          ? { distr: 3, log: 10, auto: false, range: (_u, min, max) => [min, max] }
          : { auto: false, range: (_u, min, max) => [min, max] },
      },
      axes: this.axes(),
      series: this.seriesOptions(),
      hooks: {
        drawClear: [(u) => this.paintGhosts(u)],
        setCursor: [
          (u) => {
            if (this.silent) return;
            const left = u.cursor.left ?? -1;
            this.env.cursor(this, left >= 0 ? u.posToVal(left, 'x') : null);
          },
        ],
      },
    };
    this.u = new uPlot(
      opts,
      [new Float64Array(0), ...this.main.map(() => [])] as unknown as uPlot.AlignedData,
      this.host,
    );
  }

  /** The time axis and the value axis (a log one ticks and grids decades only), in the theme's colours. */
  private axes(): uPlot.Axis[] {
    const th = theme();
    const spec = this.spec;
    const axis = { stroke: th.fg, grid: { stroke: th.grid, width: 1 }, ticks: { stroke: th.grid, width: 1 } };
    return [
      { ...axis, label: 't (s)', size: 40, labelSize: 16 },
      {
        ...axis,
        label: spec.yLabel,
        size: axisSize,
        labelSize: 16,
        ...(spec.log
          ? {
              values: logTicks,
              grid: { ...axis.grid, filter: decadesOnly },
              ticks: { ...axis.ticks, filter: decadesOnly },
            }
          : {}),
      },
    ];
  }

  /** Time, then the run's series; the legend shows their values at the cursor time. */
  private seriesOptions(): uPlot.Series[] {
    const spec = this.spec;
    // Legend values of the run's k-th series (defs put the run's series first).
    const valueText = (k: number) => {
      const t = this.env.cursorTime();
      const v = t === null ? null : this.valueAt(k, t);
      return v === null ? '—' : `${fmt(v)} ${spec.unit}`;
    };
    return [
      {
        label: 't (s)',
        value: () => {
          const t = this.env.cursorTime();
          return t === null ? '—' : `${fmt(t)} s`;
        },
      },
      ...this.main.map((s, k) => ({
        label: s.label,
        stroke: s.color,
        width: s.width,
        dash: s.dash,
        spanGaps: true,
        points: { show: false },
        value: () => valueText(k),
      })),
    ];
  }
}
