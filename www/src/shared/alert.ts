// The alert at the top of the page (role="alert"): what was wrong with a link, and what the
// page shows instead. Text only, never markup from the link.
import { byId, clear, h } from './dom';

const el = (): HTMLElement => byId('link-alert');

export function showAlert(lines: string[]): void {
  const alertEl = el();
  clear(alertEl);
  alertEl.append(h('strong', {}, 'This link could not be used as it is. '), ...lines.flatMap((l) => [l, ' ']));
  const close = h('button', { type: 'button', class: 'small' }, 'Dismiss');
  close.addEventListener('click', () => (alertEl.hidden = true));
  alertEl.append(close);
  alertEl.hidden = false;
}

export function hideAlert(): void {
  el().hidden = true;
}

/** "unknown preset" → "Unknown preset." */
export const sentence = (p: string): string => `${p[0].toUpperCase()}${p.slice(1)}.`;
