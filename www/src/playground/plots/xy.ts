// The x-y plane (paper Fig. 4a): its path builder (sub-pixel moves skipped), the equal-aspect
// scales, and the dots that mark the cursor time on each loop's path.
import uPlot from 'uplot';
import type { PlotLoop } from './specs';
import { col } from './specs';

export const xyPath: uPlot.Series.PathBuilder = (u, si) => {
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

// The scrubber's time on the x-y plot: a dot per loop.
export function drawXYMarkers(u: uPlot, loops: PlotLoop[], idx: number): void {
  if (idx < 0) return;
  const ctx = u.ctx;
  const i = idx;
  ctx.save();
  for (const l of loops) {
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

// Sets the x-y spans so one metre is as long on both axes. Changing the spans can change the
// tick labels and so the plot's size, which calls this again: converge, don't recurse.
let equalizing = false;
export function equalize(u: uPlot, cx: number, cy: number, half: number): void {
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
