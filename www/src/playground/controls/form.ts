// The parameter form. It edits the config in place at the core's paths and reports each edit;
// it never checks values itself: the core's validate() messages are shown beside the fields.
import type { Compensation, LoopConfig, Report, Scenario } from '../../../pkg/rov_sim.js';
import { byId, clear, h, lineSample, nextId } from '../../shared/dom';
import { loopStyle } from '../../shared/format';
import {
  CONTROLLER, CONTROLLER_LABEL, CONTROLLER_TYPES, DISTURBANCE, DISTURBANCE_TYPES, DOF, INITIAL, INTEGRATOR,
  OBSERVER, OBSERVER_LABEL, OBSERVER_TYPES, OTHER, REFERENCE, REFERENCE_TYPES, SINUSOID, VEHICLE, type Field,
} from '../../shared/params';
import { clone } from '../../shared/paths';
import { controllerDefaults, disturbanceDefaults, freshId, observerDefaults, referenceDefaults } from './defaults';
import { FieldKit } from './fields';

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
  private open = new Set<string>();
  private kit: FieldKit;

  constructor(
    private root: HTMLElement,
    private state: AppState,
    private presets: Record<string, Scenario>,
    private onEdit: OnEdit,
  ) {
    this.kit = new FieldKit(state, onEdit, byId('config-issues'));
  }

  /** Rebuilds the whole form from the state (after a preset, type or loop change). */
  render(): void {
    this.kit.reset();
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
    this.kit.register('name', name);
    return h('section', { class: 'ctl-section', 'aria-labelledby': 'ctl-preset-h' },
      h('h3', { id: 'ctl-preset-h' }, 'Scenario'),
      h('div', { class: 'field' }, h('label', { for: id }, 'Preset'), h('span', { class: 'row' }, select, reset),
        h('small', { class: 'hint' }, 'Choosing or resetting a preset sets every parameter to it; the compensation reading is kept.')),
      h('div', { class: 'field' },
        h('span', { class: 'label', id: 'reading-label' }, 'Compensation reading (SPEC 7.4), all proposed loops'),
        radios,
        current === null ? h('small', { class: 'hint warn' }, 'The loops use different readings; each loop shows its own below.') : null),
      h('div', { class: 'field' }, h('label', { for: name.id }, 'Label (free text)'), name, this.kit.msgFor('name')),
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
        id: freshId(this.state.config.loops, `${ctl.value}_${obs.value}`),
        observer: observerDefaults(this.presets, obs.value),
        controller: controllerDefaults(this.presets, ctl.value, this.reading() ?? 'literal'),
      };
      this.state.config.loops.push(loop);
      this.onEdit('structure', true);
    });
    const msg = this.kit.msgFor('loops');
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
    this.kit.register(`${base}.id`, idInput);

    const obsSel = this.kit.typeSelect(`${base}.observer.type`, OBSERVER_TYPES, loop.observer.type, OBSERVER_LABEL, (t) => {
      loop.observer = observerDefaults(this.presets, t);
    });
    const ctlSel = this.kit.typeSelect(`${base}.controller.type`, CONTROLLER_TYPES, loop.controller.type, CONTROLLER_LABEL, (t) => {
      loop.controller = controllerDefaults(this.presets, t, this.reading() ?? 'literal');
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
      this.kit.msgFor(`${base}.id`),
      this.kit.msgFor(base),
      obsSel,
      obsFields.length ? this.keep(`${i}:observer`, h('details', { class: 'gains' }, h('summary', {}, `observer gains (${OBSERVER_LABEL[loop.observer.type]})`), ...obsFields.map((f) => this.kit.field(f, `${base}.observer`)))) : null,
      ctlSel,
      this.keep(`${i}:controller`, h('details', { class: 'gains' }, h('summary', {}, 'controller gains'), ...ctlFields.map((f) => this.kit.field(f, `${base}.controller`)))),
    );
  }

  private referenceSection(c: Scenario): HTMLElement {
    const t = c.reference.type;
    const sel = this.kit.typeSelect('reference.type', REFERENCE_TYPES, t, { circle: 'circle (paper, eq 28)', line: 'straight line', figure_eight: 'figure-eight' }, (nt) => {
      c.reference = referenceDefaults(this.presets, nt);
    });
    return this.details('Reference trajectory', sel, ...(REFERENCE[t] ?? []).map((f) => this.kit.field(f, 'reference')));
  }

  private disturbanceSection(c: Scenario): HTMLElement {
    const d = c.disturbance;
    const sel = this.kit.typeSelect('disturbance.type', DISTURBANCE_TYPES, d.type, { paper: 'paper, eq 29 × a', constant: 'constant', zero: 'zero', sinusoids: 'sum of sinusoids' }, (nt) => {
      c.disturbance = disturbanceDefaults(nt);
    });
    const parts: (HTMLElement | null)[] = [sel, ...(DISTURBANCE[d.type] ?? []).map((f) => this.kit.field(f, 'disturbance'))];
    if (d.type === 'sinusoids') {
      d.dofs.forEach((dof, k) => {
        const base = `disturbance.dofs[${k}]`;
        const terms = dof.terms ?? [];
        const block = h('fieldset', { class: 'dof' }, h('legend', {}, `${DOF[k]} (${k === 2 ? 'N·m' : 'N'})`),
          this.kit.field({ key: 'bias', label: 'bias', unit: k === 2 ? 'N·m' : 'N', kind: 'num', range: 'finite', cite: 'eq 29' }, base));
        terms.forEach((_, j) => {
          const rm = h('button', { type: 'button', class: 'small', 'aria-label': `remove ${DOF[k]} term ${j + 1}` }, 'Remove term');
          rm.addEventListener('click', () => {
            terms.splice(j, 1);
            this.onEdit('structure', true);
          });
          block.append(h('div', { class: 'term' }, h('span', { class: 'label' }, `term ${j + 1}`), ...SINUSOID.map((f) => this.kit.field(f, `${base}.terms[${j}]`)), rm));
        });
        const add = h('button', { type: 'button', class: 'small', disabled: terms.length >= MAX_TERMS }, `Add ${DOF[k]} term`);
        add.addEventListener('click', () => {
          dof.terms = [...terms, { amplitude: 0.1, frequency: 0.5, phase: 0, wave: 'sin' }];
          this.onEdit('structure', true);
        });
        block.append(add, this.kit.msgFor(base));
        parts.push(block);
      });
    }
    return this.details('Disturbance τ_do', ...parts);
  }

  private section(title: string, base: string, fields: Field[]): HTMLElement {
    return this.details(title, ...fields.map((f) => this.kit.field(f, base)));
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

  /** Shows the core's messages beside the fields (see FieldKit.showReport). */
  showReport(report: Report, loopIndex: number[]): void {
    this.kit.showReport(report, loopIndex);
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
}
