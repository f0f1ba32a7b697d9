// The view tabs (WAI-ARIA tabs pattern: arrow keys move, the selected tab alone is in the tab
// order, each tab shows its panel).
import { byId } from './dom';
import type { View } from './share';

export type TabName = View | 'play';

const TABS: Record<TabName, string> = { play: 'tab-play', robust: 'tab-robust', tune: 'tab-tune', about: 'tab-about' };

export class Tabs {
  current: TabName = 'play';
  private tabs = [...document.querySelectorAll<HTMLButtonElement>('[role="tab"]')];

  constructor(private onSelect: (name: TabName) => void) {
    this.tabs.forEach((t, i) => {
      t.addEventListener('click', () => this.select(this.nameOf(t)));
      t.addEventListener('keydown', (e) => {
        const d = e.key === 'ArrowRight' ? 1 : e.key === 'ArrowLeft' ? -1 : 0;
        if (d) {
          const next = this.tabs[(i + d + this.tabs.length) % this.tabs.length];
          this.select(this.nameOf(next));
          next.focus();
          e.preventDefault();
        }
      });
    });
  }

  select(name: TabName): void {
    this.current = name;
    for (const o of this.tabs) {
      const on = o.id === TABS[name];
      o.setAttribute('aria-selected', String(on));
      o.tabIndex = on ? 0 : -1;
      byId(o.getAttribute('aria-controls')!).hidden = !on;
    }
    this.onSelect(name);
  }

  private nameOf(t: HTMLButtonElement): TabName {
    return (Object.keys(TABS) as TabName[]).find((k) => TABS[k] === t.id) ?? 'play';
  }
}
