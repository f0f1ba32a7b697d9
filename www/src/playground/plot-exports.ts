// The plot download buttons: PNG 2× / 3× on each plot, SVG on each panel, and the print-size
// figure of chosen panels in the "Share, embed and export" box.
import { byId, h } from '../shared/dom';
import type { Panel } from '../shared/share';
import { downloadChartPng, downloadFigure, downloadPanelSvg } from './plots/export';
import type { Plots } from './plots/plots';

const FIGURE_PANELS: Panel[] = ['trajectory', 'estimation', 'tracking', 'inputs'];

export function wireExports(plots: Plots, title: () => string, note: () => string): void {
  document.addEventListener('click', (e) => {
    const t = e.target as HTMLElement;
    const png = t.closest<HTMLButtonElement>('button[data-png]');
    if (png) {
      void downloadChartPng(plots, png.dataset.png!, Number(png.dataset.scale) || 2);
      return;
    }
    const svg = t.closest<HTMLButtonElement>('button[data-svg]');
    if (svg) downloadPanelSvg(plots, svg.dataset.svg as Panel, title());
  });
  const box = byId('figure-panels');
  const chosen = new Set<Panel>(FIGURE_PANELS);
  for (const p of FIGURE_PANELS) {
    const id = `figure-${p}`;
    const cb = h('input', { type: 'checkbox', id, checked: true });
    cb.addEventListener('change', () => (cb.checked ? chosen.add(p) : chosen.delete(p)));
    box.append(h('span', { class: 'check' }, cb, h('label', { for: id }, p)));
  }
  const pick = () => FIGURE_PANELS.filter((p) => chosen.has(p));
  byId('figure-svg').addEventListener('click', () => void downloadFigure(plots, pick(), title(), note(), 'svg'));
  byId('figure-png').addEventListener('click', () => void downloadFigure(plots, pick(), title(), note(), 'png'));
}
