// Embed mode (`#…&embed=trajectory,tracking`): only the asked panels, without the page's
// chrome, sized to the iframe. The layout itself is CSS (body.embed); this marks the body and
// says which panels exist.
import { PANELS, type Panel } from '../shared/share';

/** Marks the body for embed mode (or not). */
export function markEmbed(embed: Panel[] | null): void {
  document.body.classList.toggle('embed', embed !== null);
  if (embed) document.body.dataset.embed = embed.join(',');
  else delete document.body.dataset.embed;
}

/** Each panel's element, or null where the embed leaves it out (and hides it). */
export function panelElements(embed: Panel[] | null): Record<Panel, HTMLElement | null> {
  const out = {} as Record<Panel, HTMLElement | null>;
  for (const p of PANELS) {
    const el = document.querySelector<HTMLElement>(`[data-panel="${p}"]`);
    const shown = !embed || embed.includes(p);
    if (el) el.hidden = !shown;
    out[p] = shown ? el : null;
  }
  return out;
}
