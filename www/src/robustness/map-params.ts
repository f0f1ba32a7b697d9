// What a robustness map can sweep and show: the parameter choices (built from the base
// scenario's own loops, with the labels and units of params.ts), and the core's metric groups
// (src/sweep.rs METRIC_GROUPS) with their units per DOF.
import type { Scenario } from '../../pkg/rov_sim.js';
import { CONTROLLER, DOF, INTEGRATOR, OBSERVER, REFERENCE, VEHICLE, DISTURBANCE, type Field } from '../shared/params';
import { getPath } from '../shared/paths';
import { dofNames } from '../shared/param-lookup';
import { ACTUATORS, CURRENT, SEED, SENSORS } from '../shared/world-params';

export type Spacing = 'lin' | 'log';

export interface ParamChoice {
  path: string;
  label: string;
  /** Unit of the value set ('' = dimensionless); per DOF for a gain vector. */
  unit: string;
  units?: string[];
  group: string;
  /** A sensible default range when the parameter is picked. */
  start: number;
  stop: number;
  spacing: Spacing;
}

export const unitText = (u: string): string => (u === '' ? 'dimensionless' : u);

// Ranges for parameters the core bounds (open intervals, from params.ts) or where the
// interesting region is known: dt up to past the HGDO's RK4 limit of 2.43 ms.
const RANGES: Record<string, [number, number, Spacing]> = {
  'plant.model_error': [0, 1, 'lin'],
  'disturbance.scale': [0, 4, 'lin'],
  'integrator.dt': [2.5e-4, 4e-3, 'log'],
  beta1: [0.55, 0.95, 'lin'],
  beta2: [1.05, 1.95, 'lin'],
  lambda: [0.2, 0.99, 'lin'],
};

function rangeFor(path: string, key: string, value: unknown): [number, number, Spacing] {
  const fixed = RANGES[path] ?? RANGES[key];
  if (fixed) return fixed;
  const v = Array.isArray(value) ? value[0] : value;
  if (typeof v === 'number' && v > 0) return [Number((v / 4).toPrecision(3)), Number((v * 4).toPrecision(3)), 'log'];
  if (typeof v === 'number' && v < 0) return [Number((v * 2).toPrecision(3)), Number((v / 2).toPrecision(3)), 'lin'];
  return [0, 1, 'lin'];
}

function fromField(f: Field, path: string, label: string, group: string, base: Scenario): ParamChoice | null {
  if (f.kind !== 'num' && f.kind !== 'vec3') return null;
  const value = getPath(base, path);
  if (value === undefined) return null;
  const units = Array.isArray(f.unit) ? f.unit : undefined;
  const unit = units ? (units.every((u) => u === units[0]) ? units[0] : units.join(', ')) : String(f.unit);
  const [start, stop, spacing] = rangeFor(path, f.key, value);
  return { path, label: f.kind === 'vec3' ? `${label} (all DOF)` : label, unit, units, group, start, stop, spacing };
}

/**
 * The real-world fields (issue #24): each component of a vector whose components differ by
 * nature (σ of x in m, of ψ in rad) on its own, the others as one; a field that is off (0) in
 * the base gets its slider's span as the range (a log span from its first value above 0).
 */
function worldChoices(base: Scenario): ParamChoice[] {
  const out: ParamChoice[] = [];
  const group = 'real world: sensors, thrusters, current';
  const one = (f: Field, path: string, label: string, unit: string) => {
    // A section the base leaves out is at its defaults (off): offered over its slider's span.
    const v = getPath(base, path) ?? (f.span ? 0 : undefined);
    if (typeof v !== 'number') return;
    const [start, stop, spacing]: [number, number, Spacing] =
      v === 0 && f.span
        ? [f.span.min, f.span.max, f.span.log ? 'log' : 'lin']
        : f.key === 'seed'
          ? [0, 19, 'lin']
          : rangeFor(path, f.key, v);
    out.push({ path, label, unit, group, start, stop, spacing });
  };
  for (const [section, table] of [
    ['sensors', SENSORS],
    ['actuators', ACTUATORS],
    ['current', CURRENT],
  ] as const) {
    for (const f of table) {
      const path = `${section}.${f.key}`;
      if (f.kind === 'num') one(f, path, `${section} ${f.label}`, String(f.unit));
      else if (f.kind === 'vec3') {
        const units = Array.isArray(f.unit) ? f.unit : [String(f.unit)];
        dofNames(f).forEach((d, k) => {
          one(f, `${path}[${k}]`, `${section} ${f.label}, ${d}`, units[k] ?? units[0]);
        });
      }
    }
  }
  one(SEED, 'seed', SEED.label, '');
  return out;
}

const isMeta = (f: Field): boolean => f.key === 'compensation' || f.key === 'subtract_estimate';

/** Every parameter offered in the axis pickers, for this base. */
export function paramChoices(base: Scenario): ParamChoice[] {
  const out: ParamChoice[] = [];
  const add = (c: ParamChoice | null) => c && out.push(c);
  const g1 = 'plant and disturbance';
  for (const f of VEHICLE.filter((f) => f.key === 'model_error'))
    add(fromField(f, `plant.${f.key}`, f.label, g1, base));
  for (const f of DISTURBANCE[base.disturbance.type as keyof typeof DISTURBANCE] ?? [])
    add(fromField(f, `disturbance.${f.key}`, `disturbance ${f.label}`, g1, base));
  for (const f of (REFERENCE[base.reference.type as keyof typeof REFERENCE] ?? []).filter((f) => f.kind === 'num')) {
    add(fromField(f, `reference.${f.key}`, `reference ${f.label}`, 'reference', base));
  }
  for (const f of INTEGRATOR.filter((f) => f.key === 'dt'))
    add(fromField(f, `integrator.${f.key}`, `integrator ${f.label}`, 'integrator', base));
  const ig = base.integrator;
  const period = INTEGRATOR.find((f) => f.key === 'control_period');
  // The control rate, when the base has one (a sweep sets numbers, not "continuous"): multiples
  // of dt from dt to 41 dt, whole multiples at 3, 5, 6, 9, 11, 21 or 41 points.
  if (period && typeof ig.control_period === 'number')
    out.push({
      path: 'integrator.control_period',
      label: `integrator ${period.label}`,
      unit: 's',
      group: 'integrator',
      start: ig.dt,
      stop: Number((41 * ig.dt).toPrecision(12)),
      spacing: 'lin',
    });
  out.push(...worldChoices(base));
  const seen = new Map<string, { f: Field; n: number; part: string }>();
  base.loops.forEach((loop, i) => {
    const group = `loop ${i + 1}: ${loop.id}`;
    for (const [part, table, type] of [
      ['observer', OBSERVER, loop.observer.type],
      ['controller', CONTROLLER, loop.controller.type],
    ] as const) {
      for (const f of (table as Record<string, Field[]>)[type] ?? []) {
        if (isMeta(f)) continue;
        add(fromField(f, `loops[${i}].${part}.${f.key}`, `${loop.id}: ${f.label}`, group, base));
        const key = `${part}.${f.key}`;
        const s = seen.get(key);
        // The same key means the same thing with the same units in every loop type here.
        seen.set(key, { f, n: (s?.n ?? 0) + 1, part });
      }
    }
  });
  for (const [key, s] of seen) {
    if (s.n < 2) continue;
    const first = base.loops.findIndex((l) => getPath(l, key) !== undefined);
    const c = fromField(s.f, `loops[${first}].${key}`, `every loop's ${s.f.label}`, 'every loop that has it', base);
    if (c) add({ ...c, path: `loops[*].${key}` });
  }
  return out;
}

/** Label and unit of any path (a choice, one DOF of a gain vector), or null when unknown. */
export function describePath(path: string, choices: ParamChoice[]): { label: string; unit: string } | null {
  const hit = choices.find((c) => c.path === path);
  if (hit) return { label: hit.label, unit: hit.unit };
  const m = /^(.*)\[(\d)\]$/.exec(path);
  if (m) {
    const vec = choices.find((c) => c.path === m[1] && c.units);
    const k = Number(m[2]);
    if (vec?.units && k < vec.units.length)
      return { label: `${vec.label.replace(/ \(all DOF\)$/, '')}, ${DOF[k]}`, unit: vec.units[k] };
  }
  return null;
}

export interface MetricGroup {
  group: string;
  label: string;
  /** Per DOF (3) or one for a scalar. */
  units: string[];
  /** DOF names shown in the selector; null for a scalar metric. */
  dofs: string[] | null;
  /** Column suffixes in the core's CSV. */
  suffixes: string[];
  /** Why a value can be missing. */
  missing: string;
}

const TRACK = ['x', 'y', 'ψ'];
const FORCE = ['surge (u)', 'sway (v)', 'yaw (r)'];
const XYP = ['x', 'y', 'psi'];
const UVR = ['u', 'v', 'r'];
const NO_OBS = 'the loop has no observer, or the run ended before the steady-state window';
/** The metric menu's entry for the success share (`within_band` in the summary). */
export const SHARE = 'within_band';

export const METRICS: MetricGroup[] = [
  {
    group: 'max_abs_error_ss',
    label: 'largest steady-state tracking error max |e|',
    units: ['m', 'm', 'rad'],
    dofs: TRACK,
    suffixes: XYP,
    missing: 'the run ended before the steady-state window',
  },
  {
    group: 'settle_time',
    label: 'settling time of the tracking error (band)',
    units: ['s', 's', 's'],
    dofs: TRACK,
    suffixes: XYP,
    missing: 'never entered and stayed in the band',
  },
  {
    group: 'iae',
    label: 'IAE ∫|e| dt',
    units: ['m·s', 'm·s', 'rad·s'],
    dofs: TRACK,
    suffixes: XYP,
    missing: 'not computed',
  },
  {
    group: 'ise',
    label: 'ISE ∫e² dt',
    units: ['m²·s', 'm²·s', 'rad²·s'],
    dofs: TRACK,
    suffixes: XYP,
    missing: 'not computed',
  },
  {
    group: 'itae',
    label: 'ITAE ∫t|e| dt',
    units: ['m·s²', 'm·s²', 'rad·s²'],
    dofs: TRACK,
    suffixes: XYP,
    missing: 'not computed',
  },
  {
    group: 'est_max_ss',
    label: 'largest steady-state estimation error max |τ_d − τ̂_d|',
    units: ['N', 'N', 'N·m'],
    dofs: FORCE,
    suffixes: UVR,
    missing: NO_OBS,
  },
  {
    group: 'est_rms_ss',
    label: 'RMS steady-state estimation error |τ_d − τ̂_d|',
    units: ['N', 'N', 'N·m'],
    dofs: FORCE,
    suffixes: UVR,
    missing: NO_OBS,
  },
  {
    group: 'est_settle_time',
    label: 'settling time of the estimate (band)',
    units: ['s', 's', 's'],
    dofs: FORCE,
    suffixes: UVR,
    missing: 'the loop has no observer, or the estimate never entered and stayed in the band',
  },
  {
    group: 'control_energy',
    label: 'control energy ∫‖τ‖² dt',
    units: ['N²·s'],
    dofs: null,
    suffixes: [''],
    missing: 'not computed',
  },
  {
    group: 'tau_total_variation_ss',
    label: 'total variation of τ, steady state (chattering)',
    units: ['N', 'N', 'N·m'],
    dofs: FORCE,
    suffixes: UVR,
    missing: 'the run ended before the steady-state window',
  },
  {
    group: 'tau_rms_ss',
    label: 'RMS of τ, steady state',
    units: ['N', 'N', 'N·m'],
    dofs: FORCE,
    suffixes: UVR,
    missing: 'the run ended before the steady-state window',
  },
  {
    group: 'tau_range_ss',
    label: 'range of τ, steady state',
    units: ['N', 'N', 'N·m'],
    dofs: FORCE,
    suffixes: UVR,
    missing: 'the run ended before the steady-state window',
  },
  {
    group: 'kappa1',
    label: 'eq 26 κ1 (> 0: the stability condition holds)',
    units: ['1/s'],
    dofs: null,
    suffixes: [''],
    missing: 'eq 26 applies to the proposed controller only',
  },
  {
    // Not a column: each cell's runs that finished within the band (montecarlo.ts), as `rov-sim summary`.
    group: SHARE,
    label: 'share of runs within the band (seeds per cell)',
    units: ['%'],
    dofs: null,
    suffixes: [''],
    missing: '',
  },
];

export const metricGroup = (group: string): MetricGroup => METRICS.find((m) => m.group === group) ?? METRICS[0];

/** The core's column name for a group and DOF (`max_abs_error_ss_x`, `kappa1`). */
export function columnOf(m: MetricGroup, dof: number): string {
  const sfx = m.suffixes[m.dofs ? Math.min(dof, m.suffixes.length - 1) : 0];
  return sfx ? `${m.group}_${sfx}` : m.group;
}

export const metricUnit = (m: MetricGroup, dof: number): string =>
  m.units[m.dofs ? Math.min(dof, m.units.length - 1) : 0];

/** "max |e| in x" style name for captions. */
export const metricName = (m: MetricGroup, dof: number): string =>
  m.dofs ? `${m.label}, ${m.dofs[Math.min(dof, m.dofs.length - 1)]}` : m.label;
