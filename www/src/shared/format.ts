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

export { DASHES, PALETTE, REF_DASH, loopStyle, onThemeChange, theme, type LoopStyle } from './theme';
