// The "Share, embed and export" box: the link of the current configuration with a copy
// button, and the embed builder (pick panels, get an iframe snippet for a course page).
import { byId, h } from '../shared/dom';
import { PANELS, type Panel } from '../shared/share';

export class ShareBox {
  private embedChoice = new Set<Panel>(['trajectory', 'tracking']);

  /**
   * `urlFor(panels)`: the page's URL for an embed of these panels; `title()`: the snippet's
   * title for the current configuration.
   */
  constructor(private urlFor: (panels: Panel[]) => string, private title: () => string) {
    byId('copy-link').addEventListener('click', () => copy(byId<HTMLInputElement>('share-url'), 'Link copied.'));
    byId('copy-embed').addEventListener('click', () => copy(byId<HTMLTextAreaElement>('embed-snippet'), 'Snippet copied.'));
    const box = byId('embed-panels');
    for (const p of PANELS) {
      const id = `embed-${p}`;
      const cb = h('input', { type: 'checkbox', id, checked: this.embedChoice.has(p) });
      cb.addEventListener('change', () => {
        if (cb.checked) this.embedChoice.add(p);
        else this.embedChoice.delete(p);
        this.update();
      });
      box.append(h('span', { class: 'check' }, cb, h('label', { for: id }, p)));
    }
  }

  /** Writes the link field and the snippet for the configuration as it is now. */
  update(): void {
    byId<HTMLInputElement>('share-url').value = location.href;
    const src = this.urlFor(PANELS.filter((p) => this.embedChoice.has(p)));
    const snippet = `<iframe src="${src}" title="${this.title().replace(/"/g, '&quot;')}" width="100%" height="560" style="border:0" loading="lazy"></iframe>`;
    byId<HTMLTextAreaElement>('embed-snippet').value = snippet;
  }
}

function copy(field: HTMLInputElement | HTMLTextAreaElement, done: string): void {
  const out = byId('copy-status');
  navigator.clipboard.writeText(field.value).then(
    () => (out.textContent = done),
    () => {
      field.select();
      out.textContent = 'Copying is not allowed here: the text is selected, press Ctrl+C (⌘C).';
    },
  );
}
