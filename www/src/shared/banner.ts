// The banner at the top of the page for what keeps the page from working (the WebAssembly core
// or a worker could not load), with what to do about it. Also written by public/boot-check.js
// before the modules run (old browser, file://, scripts blocked). Text only, never markup.
import { byId, clear, h } from './dom';

export type BannerKind = 'error' | 'info';

export function showBanner(kind: BannerKind, title: string, text: string): void {
  const el = byId('banner');
  // The first error is the cause: it stays until the page is reloaded, whatever follows it.
  if (!el.hidden && el.dataset.kind === 'error') return;
  clear(el);
  el.removeAttribute('style');
  el.dataset.kind = kind;
  el.dataset.reason = title;
  el.setAttribute('role', kind === 'error' ? 'alert' : 'status');
  el.append(h('strong', {}, `${title}. `), text);
  el.hidden = false;
}

export function hideBanner(kind: BannerKind): void {
  const el = byId('banner');
  if (el.dataset.kind === kind) el.hidden = true;
}
