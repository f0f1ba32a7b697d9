// The parameter form. It edits the config in place at the core's paths and reports each edit;
// it never checks values itself: the core's validate() messages are shown beside the fields.
import type { Compensation, LoopConfig, Report, Scenario } from '../pkg/rov_sim.js';
import { byId, clear, h, lineSample, nextId } from './dom';
import { loopStyle } from './format';
import {
  CONTROLLER, CONTROLLER_LABEL, CONTROLLER_TYPES, DISTURBANCE, DISTURBANCE_TYPES, DOF, INITIAL, INTEGRATOR,
  OBSERVER, OBSERVER_LABEL, OBSERVER_TYPES, OTHER, REFERENCE, REFERENCE_TYPES, SINUSOID, VEHICLE, type Field,
} from './params';
import { clone, formatPath, getPath, parsePath, setPath } from './paths';

export interface AppState {
  preset: string;
  config: Scenario;
  /** Loop indices kept in the config but not run. */
  off: Set<number>;
  /** Log-magnitude plots of the tracking (log) and estimation (logEst) errors. */
  log: boolean;
  logEst: boolean;
}

/** `structure`: re-render the form; `value`: a number typed (debounced unless `now`). */
export type EditKind = 'value' | 'structure';
export type OnEdit = (kind: EditKind, now: boolean) => void;

export const PRESET_LABELS: Record<string, string> = {
  case1: 'Case 1 — paper Fig. 4 (μ = 0.1, a = 1)',
  case2: 'Case 2 — paper Fig. 5 (μ = 0.4, a = 2)',
  figure_eight: 'Figure-eight (not in the paper)',
  line: 'Straight line (not in the paper)',
};

const MAX_LOOPS = 8;
const MAX_TERMS = 16;

export class Controls {
  private inputs = new Map<string, HTMLElement>();
  private msgs = new Map<string, HTMLElement>();
  private open = new Set<string>();
  private general: HTMLElement;

  constructor(
    private root: HTMLElement,
    private state: AppState,
    private presets: Record<string, Scenario>,
    private onEdit: OnEdit,
  ) {
    this.general = byId('config-issues');
  }

  /** Rebuilds the whole form from the state (after a preset, type or loop change). */
  render(): void {
    this.inputs.clear();
    this.msgs.clear();
    const focusedPath = (document.activeElement as HTMLElement | null)?.dataset?.path;
    clear(this.root);
    const c = this.state.config;
    this.root.append(
      this.presetSection(),
      this.loopsSection(),
      this.section('Vehicle and model error', 'plant', VEHICLE),
      this.section('Initial state', 'initial', INITIAL),
      this.referenceSection(c),
      this.disturbanceSection(c),
      this.section('Integrator', 'integrator', INTEGRATOR),
      this.section('Recorder and metrics', '', OTHER),
    );
    if (focusedPath) this.root.querySelector<HTMLElement>(`[data-path="${CSS.escape(focusedPath)}"]`)?.focus();
  }

  // ---------------------------------------------------------------- sections

  private presetSection(): HTMLElement {
    const id = nextId('preset');
    const select = h('select', { id, 'data-path': '#preset' });
    for (const name of Object.keys(this.presets)) {
      select.append(h('option', { value: name, selected: name === this.state.preset }, PRESET_LABELS[name] ?? name));
    }
    select.addEventListener('change', () => {
      const reading = this.reading();
      this.state.preset = select.value;
      this.state.config = clone(this.presets[select.value]);
      this.state.off.clear();
      if (reading) this.setReading(reading);
      this.onEdit('structure', true);
    });
    const reset = h('button', { type: 'button', class: 'small' }, 'Reset');
    reset.addEventListener('click', () => {
      const reading = this.reading();
      this.state.config = clone(this.presets[this.state.preset]);
      this.state.off.clear();
      if (reading) this.setReading(reading);
      this.onEdit('structure', true);
    });
    const current = this.reading();
    const radios = h('div', { class: 'radios', role: 'radiogroup', 'aria-labelledby': 'reading-label' });
    for (const [value, text] of [
      ['literal', 'literal — eq 20 as printed: φ frozen at 0 while ‖φ‖ < δ (so it never starts)'],
      ['active', 'active — φ′ = −ρ2φ + e_f inside the dead zone'],
    ] as const) {
      const rid = nextId('reading');
      const input = h('input', { type: 'radio', name: 'reading', id: rid, value, checked: current === value, 'data-path': `#reading-${value}` });
      input.addEventListener('change', () => {
        if (input.checked) {
          this.setReading(value);
          this.onEdit('structure', true);
        }
      });
      radios.append(h('div', { class: 'radio' }, input, h('label', { for: rid }, text)));
    }
    const name = h('input', { type: 'text', id: nextId('name'), 'data-path': 'name', value: this.state.config.name ?? '', maxlength: 200, spellcheck: 'false', autocomplete: 'off' });
    name.addEventListener('input', () => {
      this.state.config.name = name.value;
      this.onEdit('value', false);
    });
    this.register('name', name);
    return h('section', { class: 'ctl-section', 'aria-labelledby': 'ctl-preset-h' },
      h('h3', { id: 'ctl-preset-h' }, 'Scenario'),
      h('div', { class: 'field' }, h('label', { for: id }, 'Preset'), h('span', { class: 'row' }, select, reset),
        h('small', { class: 'hint' }, 'Choosing or resetting a preset sets every parameter to it; the compensation reading is kept.')),
      h('div', { class: 'field' },
        h('span', { class: 'label', id: 'reading-label' }, 'Compensation reading (SPEC 7.4), all proposed loops'),
        radios,
        current === null ? h('small', { class: 'hint warn' }, 'The loops use different readings; each loop shows its own below.') : null),
      h('div', { class: 'field' }, h('label', { for: name.id }, 'Label (free text)'), name, this.msgFor('name')),
    );
  }

  private loopsSection(): HTMLElement {
    const loops = this.state.config.loops;
    const body = h('div', { class: 'loops' });
    loops.forEach((loop, i) => body.append(this.loopBlock(loop, i)));
    const obs = h('select', { 'aria-label': 'observer of the new loop' });
    for (const t of OBSERVER_TYPES) obs.append(h('option', { value: t }, OBSERVER_LABEL[t]));
    const ctl = h('select', { 'aria-label': 'controller of the new loop' });
    for (const t of CONTROLLER_TYPES) ctl.append(h('option', { value: t }, CONTROLLER_LABEL[t]));
    const add = h('button', { type: 'button', disabled: loops.length >= MAX_LOOPS }, 'Add loop');
    add.addEventListener('click', () => {
      const loop: LoopConfig = {
        id: this.freshId(`${ctl.value}_${obs.value}`),
        observer: this.observerDefaults(obs.value),
        controller: this.controllerDefaults(ctl.value),
      };
      this.state.config.loops.push(loop);
      this.onEdit('structure', true);
    });
    const msg = this.msgFor('loops');
    return h('section', { class: 'ctl-section', 'aria-labelledby': 'ctl-loops-h' },
      h('h3', { id: 'ctl-loops-h' }, 'Loops to compare'),
      h('small', { class: 'hint' }, 'Any observer with any controller, 1–8 loops. The paper compares proposed + FTDO, proposed + HGDO and traditional BSMC.'),
      body,
      h('div', { class: 'add-loop' }, obs, ctl, add),
      msg,
    );
  }

  private loopBlock(loop: LoopConfig, i: number): HTMLElement {
    const base = `loops[${i}]`;
    const style = loopStyle(i);
    const run = h('input', { type: 'checkbox', id: nextId('run'), checked: !this.state.off.has(i), 'data-path': `#run-${i}` });
    run.addEventListener('change', () => {
      if (run.checked) this.state.off.delete(i);
      else this.state.off.add(i);
      this.onEdit('structure', true);
    });
    const idInput = h('input', { type: 'text', id: nextId('loopid'), value: loop.id, 'data-path': `${base}.id`, spellcheck: 'false', autocomplete: 'off', maxlength: 64 });
    idInput.addEventListener('input', () => {
      loop.id = idInput.value;
      this.onEdit('value', false);
    });
    idInput.addEventListener('change', () => this.onEdit('structure', true));
    this.register(`${base}.id`, idInput);

    const obsSel = this.typeSelect(`${base}.observer.type`, OBSERVER_TYPES, loop.observer.type, OBSERVER_LABEL, (t) => {
      loop.observer = this.observerDefaults(t);
    });
    const ctlSel = this.typeSelect(`${base}.controller.type`, CONTROLLER_TYPES, loop.controller.type, CONTROLLER_LABEL, (t) => {
      loop.controller = this.controllerDefaults(t);
    });
    const remove = h('button', { type: 'button', class: 'small', disabled: this.state.config.loops.length <= 1, 'aria-label': `remove loop ${loop.id}` }, 'Remove');
    remove.addEventListener('click', () => {
      this.state.config.loops.splice(i, 1);
      const off = [...this.state.off].filter((j) => j !== i).map((j) => (j > i ? j - 1 : j));
      this.state.off = new Set(off);
      this.onEdit('structure', true);
    });
    const obsFields = OBSERVER[loop.observer.type as keyof typeof OBSERVER] ?? [];
    const ctlFields = CONTROLLER[loop.controller.type as keyof typeof CONTROLLER] ?? [];
    const legend = h('legend', {}, lineSample(style.color, style.dash, 3), ` loop ${i + 1}: `, h('code', {}, loop.id));
    return h('fieldset', { class: `loop${this.state.off.has(i) ? ' off' : ''}`, 'data-loop': i },
      legend,
      h('div', { class: 'loop-head' },
        h('span', { class: 'check' }, run, h('label', { for: run.id }, 'run')),
        h('span', { class: 'field inline' }, h('label', { for: idInput.id }, 'id'), idInput),
        remove),
      this.msgFor(`${base}.id`),
      this.msgFor(base),
      obsSel,
      obsFields.length ? this.keep(`${i}:observer`, h('details', { class: 'gains' }, h('summary', {}, `observer gains (${OBSERVER_LABEL[loop.observer.type]})`), ...obsFields.map((f) => this.field(f, `${base}.observer`)))) : null,
      ctlSel,
      this.keep(`${i}:controller`, h('details', { class: 'gains' }, h('summary', {}, 'controller gains'), ...ctlFields.map((f) => this.field(f, `${base}.controller`)))),
    );
  }

  private referenceSection(c: Scenario): HTMLElement {
    const t = c.reference.type;
    const sel = this.typeSelect('reference.type', REFERENCE_TYPES, t, { circle: 'circle (paper, eq 28)', line: 'straight line', figure_eight: 'figure-eight' }, (nt) => {
      c.reference = this.referenceDefaults(nt);
    });
    return this.details('Reference trajectory', sel, ...(REFERENCE[t] ?? []).map((f) => this.field(f, 'reference')));
  }

  private disturbanceSection(c: Scenario): HTMLElement {
    const d = c.disturbance;
    const sel = this.typeSelect('disturbance.type', DISTURBANCE_TYPES, d.type, { paper: 'paper, eq 29 × a', constant: 'constant', zero: 'zero', sinusoids: 'sum of sinusoids' }, (nt) => {
      c.disturbance = this.disturbanceDefaults(nt);
    });
    const parts: (HTMLElement | null)[] = [sel, ...(DISTURBANCE[d.type] ?? []).map((f) => this.field(f, 'disturbance'))];
    if (d.type === 'sinusoids') {
      d.dofs.forEach((dof, k) => {
        const base = `disturbance.dofs[${k}]`;
        const terms = dof.terms ?? [];
        const block = h('fieldset', { class: 'dof' }, h('legend', {}, `${DOF[k]} (${k === 2 ? 'N·m' : 'N'})`),
          this.field({ key: 'bias', label: 'bias', unit: k === 2 ? 'N·m' : 'N', kind: 'num', range: 'finite', cite: 'eq 29' }, base));
        terms.forEach((_, j) => {
          const rm = h('button', { type: 'button', class: 'small', 'aria-label': `remove ${DOF[k]} term ${j + 1}` }, 'Remove term');
          rm.addEventListener('click', () => {
            terms.splice(j, 1);
            this.onEdit('structure', true);
          });
          block.append(h('div', { class: 'term' }, h('span', { class: 'label' }, `term ${j + 1}`), ...SINUSOID.map((f) => this.field(f, `${base}.terms[${j}]`)), rm));
        });
        const add = h('button', { type: 'button', class: 'small', disabled: terms.length >= MAX_TERMS }, `Add ${DOF[k]} term`);
        add.addEventListener('click', () => {
          dof.terms = [...terms, { amplitude: 0.1, frequency: 0.5, phase: 0, wave: 'sin' }];
          this.onEdit('structure', true);
        });
        block.append(add, this.msgFor(base));
        parts.push(block);
      });
    }
    return this.details('Disturbance τ_do', ...parts);
  }

  private section(title: string, base: string, fields: Field[]): HTMLElement {
    return this.details(title, ...fields.map((f) => this.field(f, base)));
  }

  private details(title: string, ...children: (HTMLElement | null)[]): HTMLElement {
    return this.keep(title, h('details', { class: 'ctl-section' }, h('summary', {}, h('h3', {}, title)), ...children));
  }

  // Re-rendering must not fold sections the user opened: remember which were open, by key.
  private keep(key: string, d: HTMLDetailsElement): HTMLDetailsElement {
    d.open = this.open.has(key);
    d.addEventListener('toggle', () => (d.open ? this.open.add(key) : this.open.delete(key)));
    return d;
  }

  // ---------------------------------------------------------------- fields

  private typeSelect(path: string, types: readonly string[], current: string, labels: Record<string, string>, set: (t: string) => void): HTMLElement {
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

  private field(f: Field, base: string): HTMLElement {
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

  private register(path: string, input: HTMLElement): void {
    this.inputs.set(path, input);
  }

  /** The element beside a field where the core's messages for `path` (and below) go. */
  private msgFor(path: string): HTMLElement {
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

  // ---------------------------------------------------------------- helpers

  /** The reading shared by every proposed loop, or null if they differ (or there are none: literal). */
  reading(): Compensation | null {
    const r = new Set(this.state.config.loops.filter((l) => l.controller.type === 'proposed').map((l) => (l.controller as { compensation?: Compensation }).compensation ?? 'literal'));
    if (r.size === 0) return 'literal';
    return r.size === 1 ? [...r][0] : null;
  }

  private setReading(reading: Compensation): void {
    for (const l of this.state.config.loops) if (l.controller.type === 'proposed') l.controller.compensation = reading;
  }

  private freshId(stem: string): string {
    const ids = new Set(this.state.config.loops.map((l) => l.id));
    if (!ids.has(stem)) return stem;
    for (let k = 2; ; k++) if (!ids.has(`${stem}_${k}`)) return `${stem}_${k}`;
  }

  // Defaults for a type switch come from the presets, i.e. the core's own paper values.
  private observerDefaults(t: string): LoopConfig['observer'] {
    const paper = this.presets.case1.loops;
    if (t === 'ftdo') return clone(paper[0].observer);
    if (t === 'hgdo') return clone(paper[1].observer);
    return { type: 'none' };
  }

  private controllerDefaults(t: string): LoopConfig['controller'] {
    const paper = this.presets.case1.loops;
    const c = clone(t === 'traditional' ? paper[2].controller : paper[0].controller);
    if (c.type === 'proposed') c.compensation = this.reading() ?? 'literal';
    return c;
  }

  private referenceDefaults(t: string): Scenario['reference'] {
    const from = Object.values(this.presets).find((p) => p.reference.type === t);
    return clone(from ? from.reference : this.presets.case1.reference);
  }

  private disturbanceDefaults(t: string): Scenario['disturbance'] {
    if (t === 'paper') return { type: 'paper', scale: 1 };
    if (t === 'zero') return { type: 'zero' };
    if (t === 'constant') return { type: 'constant', value: [1.1, 0.9, 1.3] };
    // Eq 29 written as sinusoids, so switching starts from the paper's disturbance.
    const s = (amplitude: number, frequency: number, phase: number, wave: 'sin' | 'cos') => ({ amplitude, frequency, phase, wave });
    return {
      type: 'sinusoids', scale: 1, dofs: [
        { bias: 1.1, terms: [s(0.5, 0.2, Math.PI / 4, 'sin'), s(0.2, 0.6, Math.PI / 6, 'cos')] },
        { bias: 0.9, terms: [s(0.3, 0.3, Math.PI / 3, 'sin'), s(0.4, 0.4, Math.PI / 5, 'cos')] },
        { bias: 1.3, terms: [s(0.6, 0.1, Math.PI / 8, 'sin'), s(0.1, 0.7, Math.PI / 4, 'cos')] },
      ],
    };
  }
}

/**
 * A typed number, or the raw text when it is not one: the core then refuses it with its own
 * message (e.g. `invalid type: string "abc", expected f64`), shown beside the field.
 */
export function parseNumber(text: string): number | string {
  const t = text.trim();
  const n = Number(t);
  return t !== '' && Number.isFinite(n) ? n : t;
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
