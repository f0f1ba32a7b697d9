// A plot as PNG, with its title and legend drawn around the chart's own canvas.
import { download, safe } from '../../shared/export';
import type { ChartHandle } from './plots';

export function chartPng(hd: ChartHandle): Promise<Blob> {
  const src = hd.u.ctx.canvas;
  const dpr = src.width / Math.max(1, hd.u.width);
  const pad = Math.round(8 * dpr);
  const titleH = Math.round(22 * dpr);
  const legendH = Math.round(20 * dpr) * Math.ceil(hd.series.length / 3);
  const out = document.createElement('canvas');
  out.width = src.width + 2 * pad;
  out.height = src.height + titleH + legendH + 2 * pad;
  const ctx = out.getContext('2d');
  if (!ctx) return Promise.reject(new Error('no 2d context'));
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = '#111';
  ctx.font = `${Math.round(14 * dpr)}px system-ui, sans-serif`;
  ctx.fillText(hd.title, pad, pad + Math.round(15 * dpr));
  ctx.drawImage(src, pad, pad + titleH);
  ctx.font = `${Math.round(12 * dpr)}px system-ui, sans-serif`;
  const colW = out.width / 3;
  hd.series.forEach((s, k) => {
    const x = pad + (k % 3) * colW;
    const y = pad + titleH + src.height + Math.round(14 * dpr) + Math.floor(k / 3) * Math.round(20 * dpr);
    ctx.strokeStyle = s.color;
    ctx.lineWidth = 2 * dpr;
    ctx.setLineDash(s.dash.map((d) => d * dpr));
    ctx.beginPath();
    ctx.moveTo(x, y - 4 * dpr);
    ctx.lineTo(x + 28 * dpr, y - 4 * dpr);
    ctx.stroke();
    ctx.fillText(s.label, x + 34 * dpr, y);
  });
  return new Promise((resolve, reject) => out.toBlob((b) => (b ? resolve(b) : reject(new Error('toBlob failed'))), 'image/png'));
}

export async function downloadPng(hd: ChartHandle): Promise<void> {
  download(`rov-sim_${safe(hd.name)}.png`, await chartPng(hd));
}
