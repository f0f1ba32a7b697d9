// The robustness map's settings: defaults, the spec they give the core, and their compact form
// in share links. Link content is untrusted: `parseMap` accepts only the exact shape below and
// throws a readable reason otherwise (the page then shows it and uses the defaults).
import type { Scenario, SweepSpec } from '../../pkg/rov_sim.js';
import { METRICS, type Spacing } from './map-params';
import type { Band } from './montecarlo';

export interface AxisSetting {
  path: string;
  spacing: Spacing;
  /** Numbers, or the text typed when it is not one (the core then says why). */
  start: number | string;
  stop: number | string;
  num: number | string;
}

export interface MapSettings {
  x: AxisSetting;
  /** null: one parameter only (a strip). */
  y: AxisSetting | null;
  /** Loop ids to run; null: the loops the Playground runs. */
  loops: string[] | null;
  metric: string;
  dof: number;
  /** One colour scale for all maps, or one per loop. */
  scale: 'shared' | 'loop';
  color: 'log' | 'lin';
  /** Seeds per cell, N ≥ 1 (or the text typed): N > 1 adds a last axis, `seed`. */
  seeds: number | string;
  /** A run succeeds when every largest steady-state |e| is within this (m, m, rad). */
  band: Band;
}

/** At most this many seeds per cell: the largest grid (src/limits.rs MAX_POINTS). */
export const MAX_SEEDS = 1_000_000;

export const DEFAULT_MAP: MapSettings = {
  x: { path: 'plant.model_error', spacing: 'lin', start: 0, stop: 1, num: 21 },
  y: { path: 'disturbance.scale', spacing: 'lin', start: 0, stop: 4, num: 21 },
  loops: null,
  metric: 'max_abs_error_ss',
  dof: 0,
  scale: 'shared',
  color: 'log',
  seeds: 1,
  // `rov-sim summary`'s default band.
  band: [0.05, 0.05, 0.05],
};

export const cloneMap = (m: MapSettings): MapSettings => structuredClone(m);

/**
 * The sweep spec for the core (and for `rov-sim sweep --spec`): every metric is kept, so the
 * shown one can change without a re-run. N > 1 seeds per cell add the axis `seed` last: seeds
 * s … s + N − 1 from the base's seed s, the same in every cell and loop (common random numbers).
 */
export function buildSpec(m: MapSettings, base: Scenario, running: string[]): SweepSpec {
  const axis = (a: AxisSetting) => ({
    path: a.path,
    values: { [a.spacing === 'log' ? 'logspace' : 'linspace']: { start: a.start, stop: a.stop, num: a.num } },
  });
  const axes = [m.x, ...(m.y ? [m.y] : [])].map(axis);
  const n = seedsOf(m);
  const s = base.seed ?? 0;
  if (typeof n === 'number' && n > 1)
    axes.push({ path: 'seed', values: { linspace: { start: s, stop: s + n - 1, num: n } } });
  return { base, axes: axes as SweepSpec['axes'], loops: m.loops ?? running };
}

/** Seeds per cell, or what is wrong with the setting (naming it and its range). */
export function seedsOf(m: MapSettings): number | string {
  const n = m.seeds;
  if (typeof n === 'number' && Number.isInteger(n) && n >= 1 && n <= MAX_SEEDS) {
    if (n > 1 && [m.x, m.y].some((a) => a?.path === 'seed')) return 'seeds per cell: must be 1 when an axis is seed';
    return n;
  }
  return `seeds per cell: must be a whole number from 1 to ${MAX_SEEDS}, got ${n === '' ? 'nothing' : n}`;
}

/** A band typed as one number (x, y and ψ alike) or three, each finite and > 0; else the message. */
export function parseBand(text: string): Band | string {
  const v = text.split(',').map((t) => (t.trim() ? Number(t) : Number.NaN));
  if ((v.length === 1 || v.length === 3) && v.every((x) => Number.isFinite(x) && x > 0))
    return (v.length === 1 ? [v[0], v[0], v[0]] : v) as Band;
  return `band: one number or three (m, m, rad), each > 0, got "${text.slice(0, 40)}"`;
}

/**
 * Whether two bases give the same map: equal once the swept parameters are set aside (opening
 * a cell changes exactly those, and the map stays valid). Follows the core's path rules: `[*]`
 * is every element, a path ending at a gain vector covers all of it.
 */
export function sameBase(a: Scenario, b: Scenario, paths: string[]): boolean {
  const blank = (s: Scenario) => {
    const c: unknown = structuredClone(s);
    for (const p of paths) blankPath(c, p.split('.'));
    return JSON.stringify(c);
  };
  return blank(a) === blank(b);
}

function blankPath(node: unknown, segs: string[]): void {
  if (typeof node !== 'object' || node === null || Array.isArray(node) || segs.length === 0) return;
  const m = /^([A-Za-z][A-Za-z0-9_]*)(?:\[(\d+|\*)\])?$/.exec(segs[0]);
  if (!m) return;
  const o = node as Record<string, unknown>;
  if (!Object.hasOwn(o, m[1])) return;
  const rest = segs.slice(1);
  const visit = (get: () => unknown, set: (v: unknown) => void) => {
    if (rest.length) blankPath(get(), rest);
    else set(null);
  };
  const child = o[m[1]];
  if (m[2] === undefined)
    visit(
      () => child,
      (v) => (o[m[1]] = v),
    );
  else if (Array.isArray(child)) {
    const idx = m[2] === '*' ? child.map((_, i) => i) : [Number(m[2])].filter((i) => i < child.length);
    for (const i of idx)
      visit(
        () => child[i],
        (v) => (child[i] = v),
      );
  }
}

// ---------------------------------------------------------------- link form

type CompactAxis = [string, Spacing, number | string, number | string, number | string];
const compactAxis = (a: AxisSetting): CompactAxis => [a.path, a.spacing, a.start, a.stop, a.num];

/** The settings as a small JSON value for the link, or null when they are the defaults. */
export function compactMap(m: MapSettings): unknown {
  if (JSON.stringify(m) === JSON.stringify(DEFAULT_MAP)) return null;
  const o: Record<string, unknown> = { x: compactAxis(m.x), y: m.y ? compactAxis(m.y) : null };
  if (m.loops) o.l = m.loops;
  if (m.metric !== DEFAULT_MAP.metric) o.m = m.metric;
  if (m.dof !== DEFAULT_MAP.dof) o.d = m.dof;
  if (m.scale !== DEFAULT_MAP.scale) o.s = m.scale;
  if (m.color !== DEFAULT_MAP.color) o.c = m.color;
  if (m.seeds !== DEFAULT_MAP.seeds) o.n = m.seeds;
  if (String(m.band) !== String(DEFAULT_MAP.band)) o.b = m.band;
  return o;
}

// A config path as the core reads it (`loops[*].controller.k2`, `loops[0].observer.k1[2]`).
const PATH = /^[A-Za-z][A-Za-z0-9_]{0,39}(\[(\d{1,3}|\*)\])?(\.[A-Za-z][A-Za-z0-9_]{0,39}(\[(\d{1,3}|\*)\])?){0,7}$/;
const LOOP_ID = /^[A-Za-z0-9_-]{1,64}$/;
// Typed text that is not a number: short, printable, no markup characters needed.
const TEXT = /^[\p{L}\p{N} .,+\-_eE]{0,40}$/u;

function bad(what: string): never {
  throw new Error(what);
}

function scalar(v: unknown, what: string): number | string {
  if (typeof v === 'number' && Number.isFinite(v)) return v;
  if (typeof v === 'string' && TEXT.test(v)) return v;
  return bad(`${what} is not a number`);
}

function parseAxis(v: unknown, what: string): AxisSetting {
  if (!Array.isArray(v) || v.length !== 5) bad(`${what} is not [path, spacing, start, stop, points]`);
  const [path, spacing, start, stop, num] = v as unknown[];
  if (typeof path !== 'string' || !PATH.test(path) || /(^|\.)(__proto__|prototype|constructor)\b/.test(path))
    bad(`${what}'s parameter is not a config path`);
  if (spacing !== 'lin' && spacing !== 'log') bad(`${what}'s spacing is not "lin" or "log"`);
  return {
    path,
    spacing,
    start: scalar(start, `${what}'s start`),
    stop: scalar(stop, `${what}'s stop`),
    num: scalar(num, `${what}'s number of points`),
  };
}

/** Reads the link form back; throws with the reason on anything unexpected. */
export function parseMap(v: unknown): MapSettings {
  if (typeof v !== 'object' || v === null || Array.isArray(v) || Object.getPrototypeOf(v) !== Object.prototype)
    bad('it is not an object');
  const o = v as Record<string, unknown>;
  const unknown = Object.keys(o).filter((k) => !['x', 'y', 'l', 'm', 'd', 's', 'c', 'n', 'b'].includes(k));
  if (unknown.length) bad(`unknown part "${unknown[0].slice(0, 20)}"`);
  const m = cloneMap(DEFAULT_MAP);
  m.x = parseAxis(o.x, 'the first axis');
  m.y = o.y === null ? null : parseAxis(o.y, 'the second axis');
  if (o.l !== undefined) {
    if (
      !Array.isArray(o.l) ||
      o.l.length < 1 ||
      o.l.length > 8 ||
      !o.l.every((x) => typeof x === 'string' && LOOP_ID.test(x))
    )
      bad('the list of loops is malformed');
    m.loops = [...new Set(o.l as string[])];
  }
  if (o.m !== undefined) {
    if (typeof o.m !== 'string' || !METRICS.some((g) => g.group === o.m)) bad('unknown metric');
    m.metric = o.m;
  }
  if (o.d !== undefined) {
    if (o.d !== 0 && o.d !== 1 && o.d !== 2) bad('the DOF is not 0, 1 or 2');
    m.dof = o.d;
  }
  if (o.s !== undefined) {
    if (o.s !== 'shared' && o.s !== 'loop') bad('the colour-scale choice is malformed');
    m.scale = o.s;
  }
  if (o.c !== undefined) {
    if (o.c !== 'log' && o.c !== 'lin') bad('the colour-scale type is malformed');
    m.color = o.c;
  }
  if (o.n !== undefined) m.seeds = scalar(o.n, 'the number of seeds per cell');
  if (o.b !== undefined) {
    const b = Array.isArray(o.b) && o.b.length === 3 ? parseBand(o.b.join(',')) : '';
    if (typeof b === 'string') bad('the band is malformed');
    m.band = b;
  }
  return m;
}
