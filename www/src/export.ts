// Downloads: every channel of a loop as CSV (the CLI's columns, numbers in JS shortest
// round-trip form, so they read back to the same bits), config + metrics as JSON, each plot as
// PNG with its title and legend.
import type { ChartHandle } from './plots';
import type { LoopData, RunResult } from './protocol';

export function download(name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.rel = 'noopener';
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

// Loop ids are validated by the core to [A-Za-z0-9_-], so they are safe in file names.
const safe = (s: string): string => s.replace(/[^A-Za-z0-9_-]/g, '_').slice(0, 64) || 'loop';

export function loopCsv(d: LoopData): string {
  const n = d.channels[0]?.length ?? 0;
  const lines: string[] = [d.names.join(',')];
  for (let i = 0; i < n; i++) {
    let row = '';
    for (let c = 0; c < d.channels.length; c++) row += (c ? ',' : '') + String(d.channels[c][i]);
    lines.push(row);
  }
  return lines.join('\n') + '\n';
}

export function downloadCsv(d: LoopData): void {
  download(`rov-sim_${safe(d.id)}.csv`, new Blob([loopCsv(d)], { type: 'text/csv' }));
}

export interface JsonExport {
  generator: string;
  core_version: string;
  link: string;
  preset: string;
  /** The config that ran (the core's validated scenario, switched-off loops left out). */
  scenario: RunResult['scenario'];
  metrics: RunResult['metrics'];
  units: Record<string, string>;
}

export function downloadJson(e: JsonExport): void {
  download('rov-sim_run.json', new Blob([JSON.stringify(e, null, 2) + '\n'], { type: 'application/json' }));
}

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
