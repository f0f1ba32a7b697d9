// What each time plot shows: for every chart of the four panels, its title, axis label with
// unit, and one series per loop (plus the reference on the pose plots), from the core's channels.
import type { LoopData } from '../../core/protocol';
import { REF_COLOR, REF_DASH, type LoopStyle } from '../../shared/format';
import type { Panel } from '../../shared/share';
import { LOG_FLOOR } from './axes';

export interface PlotLoop {
  id: string;
  style: LoopStyle;
  data: LoopData;
}

export interface SeriesSpec {
  label: string;
  color: string;
  dash: number[];
  width: number;
  values: ArrayLike<number | null>;
}

export interface ChartSpec {
  name: string;
  panel: Panel;
  title: string;
  yLabel: string;
  unit: string;
  log: boolean;
  series: SeriesSpec[];
}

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

export const col = (d: LoopData, name: string): Float64Array | undefined => {
  const i = d.names.indexOf(name);
  return i < 0 ? undefined : d.channels[i];
};

export function chartSpecs(loops: PlotLoop[], log: boolean, logEst: boolean): ChartSpec[] {
  const out: ChartSpec[] = [];
  const ref = loops[0]?.data;
  POSE.forEach((p) => {
    const series: SeriesSpec[] = [];
    const r = ref && col(ref, p.ref);
    if (r) series.push({ label: 'reference', color: REF_COLOR, dash: REF_DASH, width: 1.5, values: r });
    for (const l of loops) series.push(loopSeries(l, col(l.data, p.ch)));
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
      series.push(loopSeries(l, e));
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
      if (!e || !log) return loopSeries(l, e);
      const a: (number | null)[] = new Array(e.length);
      for (let i = 0; i < e.length; i++) a[i] = Number.isFinite(e[i]) ? Math.max(Math.abs(e[i]), LOG_FLOOR) : null;
      return loopSeries(l, a);
    });
    out.push({
      name: `err-${p.ch}`, panel: 'tracking', title: `${p.sym} tracking error`,
      yLabel: log ? `|${p.sym} − ${p.sym}_d| (${p.unit}, log)` : `${p.sym} − ${p.sym}_d (${p.unit})`, unit: p.unit, log, series,
    });
  });
  DOFS.forEach((d) => {
    out.push({ name: `tau-${d.k}`, panel: 'inputs', title: `control input τ_${d.k}`, yLabel: `τ_${d.k} (${d.unit})`, unit: d.unit, log: false, series: loops.map((l) => loopSeries(l, col(l.data, `tau_${d.k}`))) });
  });
  return out;
}

function loopSeries(l: PlotLoop, values: ArrayLike<number | null> | undefined): SeriesSpec {
  return { label: l.id, color: l.style.color, dash: l.style.dash, width: 1.75, values: values ?? [] };
}

export function padTo(values: ArrayLike<number | null>, n: number): ArrayLike<number | null> {
  if (values.length === n) return values;
  const out: (number | null)[] = new Array(n).fill(null);
  for (let i = 0; i < Math.min(n, values.length); i++) out[i] = values[i];
  return out;
}
