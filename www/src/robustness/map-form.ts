// The robustness map's settings form: two axes (a parameter from the base's own list or any
// config path, a range, a number of points, linear or log spacing), the loops, and what the
// maps show. It only reads what is typed into the settings; the core judges it.
import { clear, h, lineSample, nextId } from '../shared/dom';
import { loopStyle } from '../shared/format';
import { METRICS, describePath, metricGroup, paramChoices, unitText, type ParamChoice } from './map-params';
import { parseBand, type AxisSetting, type MapSettings } from './map-settings';
import { CONTROLLER_LABEL, OBSERVER_LABEL, parseNumber } from '../shared/params';
import type { Base } from './robustness';

interface AxisInputs {
  param: HTMLSelectElement;
  path: HTMLInputElement;
  start: HTMLInputElement;
  stop: HTMLInputElement;
  num: HTMLInputElement;
  spacing: HTMLSelectElement;
  units: HTMLElement[];
}

/** `spec`: the sweep changes (validate, re-run); `display`: only the drawing does. */
export type FormChange = 'spec' | 'display';

const OTHER = '#other';
const NONE = '#none';

export class MapForm {
  choices: ParamChoice[] = [];
  private settings!: MapSettings;
  private axisInputs: AxisInputs[] = [];
  private seeds: HTMLInputElement | null = null;

  constructor(
    private form: HTMLFormElement,
    private on: { changed(kind: FormChange, now: boolean): void },
  ) {
    form.addEventListener('submit', (e) => e.preventDefault());
  }

  /** Rebuilds the form for these settings (edited in place) and this base. */
  render(settings: MapSettings, b: Base): void {
    this.settings = settings;
    this.choices = paramChoices(b.config);
    const focused = (document.activeElement as HTMLElement | null)?.dataset?.map;
    clear(this.form);
    this.axisInputs = [];
    this.form.append(
      this.axisFieldset(0, 'Horizontal axis — parameter 1', this.settings.x),
      this.axisFieldset(1, 'Vertical axis — parameter 2', this.settings.y),
      this.seedsFieldset(),
      this.loopsFieldset(b),
      this.displayFieldset(),
    );
    this.syncAxes();
    if (focused) this.form.querySelector<HTMLElement>(`[data-map="${CSS.escape(focused)}"]`)?.focus();
  }

  private axisFieldset(k: number, title: string, a: AxisSetting | null): HTMLElement {
    const param = this.paramSelect(k);
    const { inputs, pathHint } = this.axisInputsFor(k, a, param);
    this.axisInputs[k] = inputs;
    this.wireAxis(inputs);
    const { path, start, stop, num, spacing, units } = inputs;
    const field = (label: string, input: HTMLElement, unit: HTMLElement | null = null) =>
      h(
        'div',
        { class: 'field' },
        h('label', { for: input.id }, label),
        unit ? h('span', { class: 'with-unit' }, input, unit) : input,
      );
    return h(
      'fieldset',
      { class: 'map-axis', 'data-axis': k },
      h('legend', {}, title),
      field('parameter', param),
      h('div', { class: 'field' }, h('label', { for: path.id }, 'config path'), path, pathHint),
      h(
        'div',
        { class: 'range-row' },
        field('from', start, units[0]),
        field('to', stop, units[1]),
        field('points', num),
        field('spacing', spacing),
      ),
    );
  }

  /** Axis `k`'s parameter menu: the base's own parameters by group, then any config path (axis 1: or none). */
  private paramSelect(k: number): HTMLSelectElement {
    const param = h('select', { id: nextId('mp'), 'data-map': `param${k}` });
    if (k === 1) param.append(h('option', { value: NONE }, 'none — one parameter only (a strip)'));
    const groups = new Map<string, HTMLOptGroupElement>();
    for (const c of this.choices) {
      let g = groups.get(c.group);
      if (!g) {
        g = h('optgroup', { label: c.group });
        groups.set(c.group, g);
        param.append(g);
      }
      g.append(h('option', { value: c.path }, `${c.label} (${unitText(c.unit)})`));
    }
    param.append(h('option', { value: OTHER }, 'other — type a config path'));
    return param;
  }

  /** Axis `k`'s path, range, count and spacing inputs, showing `a`. */
  private axisInputsFor(
    k: number,
    a: AxisSetting | null,
    param: HTMLSelectElement,
  ): { inputs: AxisInputs; pathHint: HTMLElement } {
    const path = h('input', {
      type: 'text',
      id: nextId('mpath'),
      'data-map': `path${k}`,
      value: a?.path ?? '',
      spellcheck: 'false',
      autocomplete: 'off',
      maxlength: 200,
      'aria-describedby': '',
    });
    const num = (key: 'start' | 'stop' | 'num', v: unknown) =>
      h('input', {
        type: 'text',
        inputmode: 'decimal',
        id: nextId('mn'),
        'data-map': `${key}${k}`,
        value: v === undefined ? '' : String(v),
        spellcheck: 'false',
        autocomplete: 'off',
      });
    const start = num('start', a?.start ?? 0);
    const stop = num('stop', a?.stop ?? 1);
    const count = num('num', a?.num ?? 11);
    count.inputMode = 'numeric';
    const spacing = h(
      'select',
      { id: nextId('msp'), 'data-map': `spacing${k}` },
      h('option', { value: 'lin', selected: a?.spacing !== 'log' }, 'linear (evenly spaced)'),
      h('option', { value: 'log', selected: a?.spacing === 'log' }, 'logarithmic (geometric; both ends > 0)'),
    );
    const units = [h('span', { class: 'unit' }), h('span', { class: 'unit' })];
    const pathHint = h(
      'small',
      { class: 'hint', id: nextId('mph') },
      'Any number in the scenario JSON: a gain vector sets all three DOF, [2] one of them, loops[*] every loop that has it.',
    );
    path.setAttribute('aria-describedby', pathHint.id);
    return { inputs: { param, path, start, stop, num: count, spacing, units }, pathHint };
  }

  /** Picking a parameter fills in its range; any edit is read (Enter: at once). */
  private wireAxis({ param, path, start, stop, num, spacing }: AxisInputs): void {
    param.addEventListener('change', () => {
      if (param.value === OTHER) {
        path.focus();
      } else if (param.value !== NONE) {
        const c = this.choices.find((x) => x.path === param.value);
        path.value = param.value;
        if (c) {
          start.value = String(c.start);
          stop.value = String(c.stop);
          spacing.value = c.spacing;
        }
      }
      this.readForm();
    });
    for (const el of [path, start, stop, num]) {
      el.addEventListener('input', () => this.readForm());
      el.addEventListener('keydown', (e) => {
        if (e.key === 'Enter') this.readForm(true);
      });
    }
    spacing.addEventListener('change', () => this.readForm());
  }

  /** Seeds per cell: N > 1 runs every cell over N seeds (a last axis, `seed`). */
  private seedsFieldset(): HTMLElement {
    const s = this.settings;
    const seeds = h('input', {
      type: 'text',
      inputmode: 'numeric',
      id: nextId('mn'),
      'data-map': 'seeds',
      value: String(s.seeds),
      spellcheck: 'false',
      autocomplete: 'off',
    });
    this.seeds = seeds;
    const read = (now: boolean) => {
      s.seeds = parseNumber(seeds.value);
      this.on.changed('spec', now);
    };
    seeds.addEventListener('input', () => read(false));
    seeds.addEventListener('keydown', (e) => e.key === 'Enter' && read(true));
    return h(
      'fieldset',
      { class: 'map-seeds' },
      h('legend', {}, 'Seeds per cell (Monte Carlo)'),
      h('div', { class: 'field' }, h('label', { for: seeds.id }, 'seeds per cell N'), seeds),
      h(
        'small',
        { class: 'hint' },
        'N > 1: each cell runs seeds s … s + N − 1 (s: the base’s seed), the same in every cell and loop, and shows the median of its runs, or their share within the band.',
      ),
    );
  }

  private loopsFieldset(b: Base): HTMLElement {
    const chosen = this.settings.loops ?? b.running;
    const box = h('fieldset', { class: 'map-loops' }, h('legend', {}, 'Loops (one heatmap each)'));
    b.config.loops.forEach((l, i) => {
      const id = nextId('ml');
      const st = loopStyle(i);
      const cb = h('input', {
        type: 'checkbox',
        id,
        value: l.id,
        checked: chosen.includes(l.id),
        'data-map': `loop-${l.id}`,
      });
      cb.addEventListener('change', () => {
        const ids = [...box.querySelectorAll<HTMLInputElement>('input[type="checkbox"]')]
          .filter((x) => x.checked)
          .map((x) => x.value);
        this.settings.loops = JSON.stringify(ids) === JSON.stringify(b.running) ? null : ids;
        this.on.changed('spec', true);
      });
      box.append(
        h(
          'div',
          { class: 'check' },
          cb,
          h(
            'label',
            { for: id },
            lineSample(st.color, st.dash, 3),
            ' ',
            h('code', {}, l.id),
            ` — ${short(OBSERVER_LABEL[l.observer.type])} + ${short(CONTROLLER_LABEL[l.controller.type])}`,
          ),
        ),
      );
    });
    const missing = (this.settings.loops ?? []).filter((id) => !b.config.loops.some((l) => l.id === id));
    if (missing.length)
      box.append(h('small', { class: 'hint warn' }, `Not in the base scenario: ${missing.join(', ')}.`));
    box.append(h('small', { class: 'hint' }, 'Default: the loops the Playground runs.'));
    return box;
  }

  private displayFieldset(): HTMLElement {
    const s = this.settings;
    const metric = h('select', { id: nextId('mm'), 'data-map': 'metric' });
    for (const m of METRICS)
      metric.append(
        h(
          'option',
          { value: m.group, selected: m.group === s.metric },
          `${m.label} (${m.units.every((u) => u === m.units[0]) ? m.units[0] : m.units.join(', ')})`,
        ),
      );
    const dof = h('select', { id: nextId('md'), 'data-map': 'dof' });
    const fillDof = () => {
      const g = metricGroup(metric.value);
      clear(dof);
      if (g.dofs) {
        for (const [k, d] of g.dofs.entries())
          dof.append(h('option', { value: k, selected: k === s.dof }, `${d} (${g.units[k]})`));
      } else dof.append(h('option', { value: 0 }, 'one value per run'));
      dof.disabled = !g.dofs;
    };
    fillDof();
    const scale = h(
      'select',
      { id: nextId('ms'), 'data-map': 'scale' },
      h('option', { value: 'shared', selected: s.scale === 'shared' }, 'one scale for all loops (compare loops)'),
      h('option', { value: 'loop', selected: s.scale === 'loop' }, 'one scale per loop (see each map’s detail)'),
    );
    const color = h(
      'select',
      { id: nextId('mc'), 'data-map': 'color' },
      h('option', { value: 'log', selected: s.color === 'log' }, 'logarithmic'),
      h('option', { value: 'lin', selected: s.color === 'lin' }, 'linear'),
    );
    const apply = () => {
      s.metric = metric.value;
      s.dof = Number(dof.value) || 0;
      s.scale = scale.value === 'loop' ? 'loop' : 'shared';
      s.color = color.value === 'lin' ? 'lin' : 'log';
      this.on.changed('display', true);
    };
    metric.addEventListener('change', () => {
      s.dof = Math.min(s.dof, (metricGroup(metric.value).dofs?.length ?? 1) - 1);
      fillDof();
      apply();
    });
    for (const el of [dof, scale, color]) el.addEventListener('change', apply);
    const field = (label: string, input: HTMLElement) =>
      h('div', { class: 'field' }, h('label', { for: input.id }, label), input);
    return h(
      'fieldset',
      { class: 'map-display' },
      h('legend', {}, 'What the maps show (no re-run needed)'),
      field('metric', metric),
      field('DOF', dof),
      field('colour scale', scale),
      field('colour scale type', color),
      this.bandField(),
    );
  }

  /** The success band (display only): kept in the settings only when it reads as one. */
  private bandField(): HTMLElement {
    const s = this.settings;
    const same = s.band.every((b) => b === s.band[0]);
    const band = h('input', {
      type: 'text',
      id: nextId('mb'),
      'data-map': 'band',
      value: same ? String(s.band[0]) : s.band.join(', '),
      spellcheck: 'false',
      autocomplete: 'off',
    });
    const why = h('small', { class: 'hint error', id: nextId('mbe'), 'aria-live': 'polite' });
    band.setAttribute('aria-describedby', why.id);
    band.addEventListener('input', () => {
      const b = parseBand(band.value);
      why.textContent = typeof b === 'string' ? b : '';
      band.setAttribute('aria-invalid', String(typeof b === 'string'));
      if (typeof b === 'string') return;
      s.band = b;
      this.on.changed('display', true);
    });
    return h('div', { class: 'field' }, h('label', { for: band.id }, 'band x, y, ψ (m, m, rad)'), band, why);
  }

  /** Unit labels and the parameter selects follow the paths typed. */
  private syncAxes(): void {
    this.axisInputs.forEach((a, k) => {
      const none = k === 1 && this.settings.y === null;
      const known = this.choices.some((c) => c.path === a.path.value);
      a.param.value = none ? NONE : known ? a.path.value : OTHER;
      for (const el of [a.path, a.start, a.stop, a.num, a.spacing]) el.disabled = none;
      const d = describePath(a.path.value, this.choices);
      for (const u of a.units) u.textContent = none ? '' : d ? unitText(d.unit) : 'unit of the config field';
    });
  }

  private readForm(now = false): void {
    const ax = (a: AxisInputs): AxisSetting => ({
      path: a.path.value.trim(),
      spacing: a.spacing.value === 'log' ? 'log' : 'lin',
      start: parseNumber(a.start.value),
      stop: parseNumber(a.stop.value),
      num: parseNumber(a.num.value),
    });
    this.settings.x = ax(this.axisInputs[0]);
    this.settings.y = this.axisInputs[1].param.value === NONE ? null : ax(this.axisInputs[1]);
    this.syncAxes();
    this.on.changed('spec', now);
  }

  /** Marks the fields a core message names (`axes[k].path`, `axes[k].values…`); null clears. */
  markInvalid(message: string | null): void {
    for (const a of this.axisInputs)
      for (const el of [a.path, a.start, a.stop, a.num]) el.removeAttribute('aria-invalid');
    if (message?.startsWith('seeds per cell')) this.seeds?.setAttribute('aria-invalid', 'true');
    else this.seeds?.removeAttribute('aria-invalid');
    const m = message ? /^axes\[(\d)\]\.(path|values)/.exec(message) : null;
    const a = m ? this.axisInputs[Number(m[1])] : undefined;
    if (a && m)
      for (const el of m[2] === 'path' ? [a.path] : [a.start, a.stop, a.num]) el.setAttribute('aria-invalid', 'true');
  }
}

/** "FTDO (eq 5–7)" → "FTDO"; "none" → "no observer". */
export const short = (label: string | undefined): string =>
  label === 'none' ? 'no observer' : (label ?? '').replace(/ \(.*\)$/, '').replace(/^proposed: /, 'proposed ');
