// The form's fields: one input per config path (text, select, checkbox, per-DOF vector,
// optional number), each with its unit, range and citation, and the place beside it where the
// core's validation messages go. Values are written into the config at the core's own paths.
import type { Report } from '../../../pkg/rov_sim.js';
import { clear, h, nextId } from '../../shared/dom';
import { DOF, parseNumber, type Field } from '../../shared/params';
import { formatPath, getPath, parsePath, setPath } from '../../shared/paths';
import type { AppState, OnEdit } from './form';

export class FieldKit {
  private inputs = new Map<string, HTMLElement>();
  private msgs = new Map<string, HTMLElement>();

  constructor(private state: AppState, private onEdit: OnEdit, private general: HTMLElement) {}

  /** Forgets every field (the form is about to be rebuilt). */
  reset(): void {
    this.inputs.clear();
    this.msgs.clear();
  }

  typeSelect(path: string, types: readonly string[], current: string, labels: Record<string, string>, set: (t: string) => void): HTMLElement {
    const id = nextId('type');
    const sel = h('select', { id, 'data-path': path });
    for (const t of types) sel.append(h('option', { value: t, selected: t === current }, labels[t] ?? t));
    sel.addEventListener('change', () => {
      set(sel.value);
      this.onEdit('structure', true);
    });
    this.register(path, sel);
    const what = path.split('.').slice(-2, -1)[0];
    return h('div', { class: 'field' }, h('label', { for: id }, what === 'reference' || what === 'disturbance' ? 'type' : what), sel, this.msgFor(path));
  }

  field(f: Field, base: string): HTMLElement {
    const path = base ? `${base}.${f.key}` : f.key;
    const value = getPath(this.state.config, path);
    const hintId = nextId('hint');
    const hint = h('small', { class: 'hint', id: hintId }, `${f.range} · ${f.cite}${f.help ? ` · ${f.help}` : ''}`);
    if (f.kind === 'vec3' || f.kind === 'vec2') return this.vector(f, path, value, hint, hintId);
    const id = nextId('f');
    const unit = typeof f.unit === 'string' && f.unit ? h('span', { class: 'unit' }, f.unit) : null;
    const label = h('label', { for: id }, f.label);
    let input: HTMLInputElement | HTMLSelectElement;
    if (f.kind === 'select') {
      input = h('select', { id, 'data-path': path, 'aria-describedby': hintId });
      const cur = value === undefined || value === null ? f.options?.[0] : String(value);
      for (const o of f.options ?? []) input.append(h('option', { value: o, selected: o === cur }, o));
      const sel = input;
      sel.addEventListener('change', () => {
        setPath(this.state.config, path, sel.value);
        this.onEdit(path.endsWith('compensation') ? 'structure' : 'value', true);
      });
    } else if (f.kind === 'bool') {
      input = h('input', { type: 'checkbox', id, 'data-path': path, checked: value !== false, 'aria-describedby': hintId });
      const cb = input;
      cb.addEventListener('change', () => {
        setPath(this.state.config, path, cb.checked);
        this.onEdit('value', true);
      });
    } else if (f.kind === 'optnum') {
      return this.optional(f, path, value, hint, hintId);
    } else {
      input = this.numberInput(path, value, id, hintId);
    }
    this.register(path, input);
    return h('div', { class: 'field' }, label, h('span', { class: 'with-unit' }, input, unit), hint, this.msgFor(path));
  }

  private numberInput(path: string, value: unknown, id: string, describedBy: string, onSet?: (v: unknown) => void): HTMLInputElement {
    const input = h('input', {
      type: 'text', inputmode: 'decimal', id, 'data-path': path, value: value === undefined ? '' : String(value),
      spellcheck: 'false', autocomplete: 'off', 'aria-describedby': describedBy,
    });
    const commit = (now: boolean) => {
      const v = parseNumber(input.value);
      if (onSet) onSet(v);
      else setPath(this.state.config, path, v);
      this.onEdit('value', now);
    };
    input.addEventListener('input', () => commit(false));
    input.addEventListener('change', () => commit(true));
    input.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') commit(true);
    });
    return input;
  }

  private vector(f: Field, path: string, value: unknown, hint: HTMLElement, hintId: string): HTMLElement {
    const arr = Array.isArray(value) ? value : [];
    const n = f.kind === 'vec3' ? 3 : 2;
    const names = n === 3 ? (f.key === 'eta' ? ['x', 'y', 'ψ'] : f.key === 'nu' ? ['u', 'v', 'r'] : DOF) : ['x', 'y'];
    const units = Array.isArray(f.unit) ? f.unit : [f.unit, f.unit, f.unit];
    const same = n === 3 && arr.length === 3 && arr.every((x) => Object.is(x, arr[0])) && !['eta', 'nu', 'm', 'd_non', 'd_lin', 'value'].includes(f.key);
    const link = n === 3 ? h('button', { type: 'button', class: 'link small', 'aria-pressed': same ? 'true' : 'false', title: 'same value for surge, sway and yaw' }, 'same for all DOF') : null;
    const inputs: HTMLInputElement[] = [];
    for (let k = 0; k < n; k++) {
      const id = nextId('v');
      const compPath = `${path}[${k}]`;
      const input = this.numberInput(compPath, arr[k], id, hintId, (v) => {
        const target = getPath(this.state.config, path);
        if (!Array.isArray(target)) return;
        if (link?.getAttribute('aria-pressed') === 'true') {
          for (let j = 0; j < n; j++) {
            target[j] = v;
            if (j !== k) inputs[j].value = input.value;
          }
        } else target[k] = v;
      });
      inputs.push(input);
      this.register(compPath, input);
    }
    link?.addEventListener('click', () => {
      const on = link.getAttribute('aria-pressed') !== 'true';
      link.setAttribute('aria-pressed', String(on));
      if (on) {
        const target = getPath(this.state.config, path);
        if (Array.isArray(target)) {
          for (let j = 1; j < n; j++) {
            target[j] = target[0];
            inputs[j].value = inputs[0].value;
          }
          this.onEdit('value', true);
        }
      }
    });
    const legendId = nextId('lg');
    const group = h('div', { class: 'field vec', role: 'group', 'aria-labelledby': legendId, 'data-path': path },
      h('span', { class: 'label', id: legendId }, f.label),
      h('div', { class: 'vec-inputs' }, ...inputs.map((input, k) => h('span', { class: 'comp' },
        h('label', { for: input.id }, names[k]), input, units[k] ? h('span', { class: 'unit' }, units[k]) : null)), link),
      hint,
      this.msgFor(path));
    return group;
  }

  private optional(f: Field, path: string, value: unknown, hint: HTMLElement, hintId: string): HTMLElement {
    const on = value !== null && value !== undefined;
    const cbId = nextId('opt');
    const cb = h('input', { type: 'checkbox', id: cbId, checked: on, 'data-path': `${path}#on` });
    const id = nextId('f');
    const input = this.numberInput(path, on ? value : this.state.config.integrator.dt * 10, id, hintId);
    input.disabled = !on;
    cb.addEventListener('change', () => {
      input.disabled = !cb.checked;
      setPath(this.state.config, path, cb.checked ? parseNumber(input.value) : null);
      this.onEdit('value', true);
    });
    this.register(path, input);
    return h('div', { class: 'field' },
      h('span', { class: 'check' }, cb, h('label', { for: cbId }, f.label)),
      h('span', { class: 'with-unit' }, h('label', { for: id, class: 'visually-hidden' }, `${f.label} value`), input, h('span', { class: 'unit' }, String(f.unit))),
      hint, this.msgFor(path));
  }

  register(path: string, input: HTMLElement): void {
    this.inputs.set(path, input);
  }

  /** The element beside a field where the core's messages for `path` (and below) go. */
  msgFor(path: string): HTMLElement {
    const msg = h('span', { class: 'msg', id: nextId('msg'), 'data-msg-for': path, 'aria-live': 'polite' });
    this.msgs.set(path, msg);
    for (const [p, i] of this.inputs) {
      if (p === path || p.startsWith(`${path}[`)) i.setAttribute('aria-describedby', `${i.getAttribute('aria-describedby') ?? ''} ${msg.id}`.trim());
    }
    return msg;
  }

  // ---------------------------------------------------------------- messages

  /**
   * Shows the core's errors and warnings beside the fields whose path they name, walking up
   * the path (`k2[1]` → `k2` → the loop) until a field shows it; the rest go to the top box.
   * `loopIndex` maps the run config's loop indices (switched-off loops removed) back to ours.
   */
  showReport(report: Report, loopIndex: number[]): void {
    for (const m of this.msgs.values()) m.replaceChildren();
    for (const i of this.inputs.values()) i.removeAttribute('aria-invalid');
    clear(this.general);
    const place = (path: string, message: string, kind: 'error' | 'warning') => {
      const exact = remapLoops(path, loopIndex);
      const text = kind === 'error' ? message : `warning: ${message}`;
      if (kind === 'error') {
        const input = this.inputs.get(exact);
        if (input) input.setAttribute('aria-invalid', 'true');
        else for (const [p, i] of this.inputs) if (p.startsWith(`${exact}[`) || p.startsWith(`${exact}.`)) i.setAttribute('aria-invalid', 'true');
      }
      for (let p: string | null = exact; p; p = parentOf(p)) {
        const msg = this.msgs.get(p);
        if (msg) {
          msg.append(h('span', { class: kind }, text));
          // Unfold the sections holding the message, or it would be invisible.
          for (let d = msg.closest('details'); d; d = d.parentElement?.closest('details') ?? null) d.open = true;
          return;
        }
      }
      this.general.append(h('p', { class: kind }, path ? `${path}: ${text}` : text));
    };
    for (const e of report.errors) place(e.path, e.message, 'error');
    for (const w of report.warnings) place(w.path, w.message, 'warning');
  }

}

function remapLoops(path: string, loopIndex: number[]): string {
  return path.replace(/^loops\[(\d+)\]/, (m, k: string) => (loopIndex[Number(k)] !== undefined ? `loops[${loopIndex[Number(k)]}]` : m));
}

function parentOf(path: string): string | null {
  try {
    const segs = parsePath(path);
    return segs.length > 1 ? formatPath(segs.slice(0, -1)) : null;
  } catch {
    return null;
  }
}
