// Number formatting and the page's palette. Display rounds; the exact value always rides along
// in a data-value attribute (String(x) round-trips a double exactly).

export function fmt(v: number | null | undefined, digits = 4): string {
  if (v === null || v === undefined) return '—';
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (Number.isInteger(v) && a < 1e9) return String(v);
  if (a < 1e-3 || a >= 1e5) return v.toExponential(digits - 1).replace('e', 'e');
  return Number(v.toPrecision(digits)).toString();
}

export const exact = (v: number | null | undefined): string => (v === null || v === undefined ? 'null' : String(v));

// Okabe–Ito (colour-blind safe), each loop also with its own dash pattern so colour is never
// the only cue. Yellow is left out: too pale on white.
export const PALETTE = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000', '#8C6D1F'];
export const DASHES: number[][] = [[], [10, 5], [3, 3], [12, 4, 3, 4], [6, 3], [2, 5], [14, 4], [4, 2, 4, 8]];
export const REF_COLOR = '#444444';
export const REF_DASH = [6, 4];

export interface LoopStyle { color: string; dash: number[] }
export const loopStyle = (i: number): LoopStyle => ({ color: PALETTE[i % PALETTE.length], dash: DASHES[i % DASHES.length] });
