// Wiring: link → state → form; edits → worker run → plots, tables, animation; state → link.
// The Robustness tab maps the current configuration over one or two parameters (robustness.ts).
import './style.css';
import type { Compensation, Scenario } from '../pkg/rov_sim.js';
import { Animation } from './animation';
import { Controls, PRESET_LABELS, type AppState, type EditKind } from './controls';
import { byId, clear, h, lineSample } from './dom';
import { downloadCsv, downloadJson, downloadPng } from './export';
import { loopStyle, type LoopStyle } from './format';
import { clone } from './paths';
import { Plots, type PlotLoop } from './plots';
import type { RunResult, StabilityEntry } from './protocol';
import { Runner } from './runner';
import { DEFAULT_MAP, type MapSettings } from './map-settings';
import { Robustness, type Base } from './robustness';
import { applyPatch, decodeLink, diff, encodeLink, PANELS, type Panel, type View } from './share';
import { renderClaims, renderMetrics, renderStability } from './tables';

const DEBOUNCE_MS = 250;
const DEFAULT_PRESET = 'case1';

let presets: Record<string, Scenario> = {};
let coreVersion = '';
let state: AppState;
let controls: Controls;
let plots: Plots;
let anim: Animation | null = null;
let embed: Panel[] | null = null;
let lastResult: RunResult | null = null;
let lastRunJson = '';
let loopIndex: number[] = []; // run-config loop index → state loop index, per current run
let fromLink = false; // the run in flight came from a link: a validation error falls back
let writtenHash = '';
let debounce = 0;
let editStarted: number | null = null; // first edit since the last run was asked for
let runAskedAt = 0;
let robust: Robustness | null = null;
let linkMap: MapSettings | null = null; // map settings of the link, until the view exists
let view: View | 'play' = 'play';

const statusEl = byId('status');
const statusText = byId('status-text');
const progress = byId<HTMLProgressElement>('progress');
const alertEl = byId('link-alert');

function setStatus(s: 'loading' | 'running' | 'finished' | 'invalid' | 'error', text: string): void {
  statusEl.dataset.state = s;
  statusText.textContent = text;
  progress.hidden = s !== 'running';
}

function showAlert(lines: string[]): void {
  clear(alertEl);
  alertEl.append(h('strong', {}, 'This link could not be used as it is. '), ...lines.flatMap((l) => [l, ' ']));
  const close = h('button', { type: 'button', class: 'small' }, 'Dismiss');
  close.addEventListener('click', () => (alertEl.hidden = true));
  alertEl.append(close);
  alertEl.hidden = false;
}

// ------------------------------------------------------------------- state and links

function presetState(name: string): AppState {
  return { preset: name, config: clone(presets[name]), off: new Set(), log: false, logEst: false };
}

/** Reads the location hash; anything wrong is shown and the preset is used instead. */
function loadFromHash(): void {
  const { state: link, problems, mapProblem } = decodeLink(location.hash, Object.keys(presets), DEFAULT_PRESET);
  embed = link.embed;
  linkMap = link.map;
  view = link.view ?? 'play';
  let next = presetState(link.preset);
  next.log = link.log;
  next.logEst = link.logEst;
  const fatal = problems.filter((p) => !p.startsWith('unknown link parameter') && !p.startsWith('unknown embed'));
  if (fatal.length === 0) {
    try {
      next.config = applyPatch(presets[link.preset], link.patch);
      next.off = new Set(link.off.filter((i) => i < next.config.loops.length));
    } catch (e) {
      fatal.push(`the configuration in the link does not fit preset “${link.preset}” (${e instanceof Error ? e.message : String(e)})`);
      next = presetState(link.preset);
      next.log = link.log;
      next.logEst = link.logEst;
    }
  }
  const all = [...problems.filter((p) => !fatal.includes(p)), ...fatal];
  const lines = all.map((p) => `${p[0].toUpperCase()}${p.slice(1)}.`);
  if (fatal.length) lines.push(`Showing the preset “${PRESET_LABELS[next.preset] ?? next.preset}” instead.`);
  if (mapProblem) lines.push(`${mapProblem[0].toUpperCase()}${mapProblem.slice(1)}; showing the default map settings instead.`);
  if (lines.length > 0) showAlert(lines);
  else alertEl.hidden = true;
  state = next;
  fromLink = fatal.length === 0 && (link.patch.length > 0 || link.off.length > 0);
}

function linkHash(forEmbed: Panel[] | null = embed): string {
  let patch: [string, unknown][] = [];
  try {
    patch = diff(presets[state.preset], state.config);
  } catch {
    patch = [];
  }
  // The map and the tab belong to the full page, not to embeds.
  const full = forEmbed === null;
  return '#' + encodeLink({
    preset: state.preset, patch, off: [...state.off].sort(), log: state.log, logEst: state.logEst, embed: forEmbed,
    map: full ? robust?.settings ?? linkMap : null, view: full && view !== 'play' ? view : null,
  });
}

function writeHash(): void {
  const hash = linkHash();
  writtenHash = hash;
  if (location.hash !== hash) history.replaceState(null, '', hash);
  const url = new URL(location.href);
  byId<HTMLInputElement>('share-url').value = url.href;
  const full = new URL(location.href);
  full.hash = linkHash(null);
  byId<HTMLAnchorElement>('open-full').href = full.href;
  updateEmbedSnippet();
}

// ------------------------------------------------------------------- runs

function runConfig(): { config: Scenario; index: number[] } {
  const config = clone(state.config);
  const index: number[] = [];
  config.loops = state.config.loops.filter((_, i) => {
    if (state.off.has(i)) return false;
    index.push(i);
    return true;
  });
  return { config, index };
}

function requestRun(force = false): void {
  clearTimeout(debounce);
  writeHash();
  robust?.baseChanged();
  const { config, index } = runConfig();
  const json = JSON.stringify(config);
  if (!force && json === lastRunJson) {
    editStarted = null;
    return;
  }
  lastRunJson = json;
  loopIndex = index;
  // The edit that asked for this run (or the page's start, for the first run).
  runAskedAt = editStarted ?? (lastResult ? performance.now() : 0);
  editStarted = null;
  runner.run(config);
  progress.value = 0;
  setStatus('running', 'Running…');
}

function onEdit(kind: EditKind, now: boolean): void {
  editStarted ??= performance.now();
  fromLink = false;
  if (kind === 'structure') controls.render();
  clearTimeout(debounce);
  if (now) requestRun();
  else debounce = window.setTimeout(() => requestRun(), DEBOUNCE_MS);
}

function stylesOf(ids: string[]): Map<string, LoopStyle> {
  const m = new Map<string, LoopStyle>();
  ids.forEach((id, k) => m.set(id, loopStyle(loopIndex[k] ?? k)));
  return m;
}

function claimsCase(): 1 | 2 {
  return state.preset === 'case2' ? 2 : 1;
}

function showClaims(): void {
  const root = byId('claims');
  const c = claimsCase();
  const reading: Compensation = controls.reading() ?? 'literal';
  const report = runner.claims(c, reading);
  const note = `Computed by the core from the paper’s own configurations (not your edits): claims 1–4 on case ${c}, claim 5 compares case 2 with case 1; compensation reading “${reading}”. Thresholds for “about”, “far”, “barely” are in src/claims.rs.`;
  renderClaims(root, report, note);
  root.dataset.state = report ? 'ready' : 'pending';
  root.dataset.key = `${c}:${reading}`;
}

function renderLegend(result: RunResult, styles: Map<string, LoopStyle>): void {
  const legend = byId('legend');
  clear(legend);
  const list = h('ul', {});
  list.append(h('li', {}, lineSample('#444444', [6, 4], 2), ' reference η_d'));
  for (const m of result.metrics) {
    const st = styles.get(m.id)!;
    list.append(h('li', {}, lineSample(st.color, st.dash, 3), ' ', h('code', {}, m.id), ` — ${m.observer} + ${m.controller}${m.compensation ? ` (${m.compensation})` : ''}`));
  }
  legend.append(list);
}

function renderExports(result: RunResult): void {
  const box = byId('export-csv');
  clear(box);
  for (const l of result.loops) {
    const b = h('button', { type: 'button', 'data-csv': l.id }, `CSV: ${l.id}`);
    b.addEventListener('click', () => downloadCsv(l));
    box.append(b);
  }
}

const runner = new Runner({
  ready(version, all) {
    presets = all;
    coreVersion = version;
    byId('about-version').textContent = `Core version ${version}.`;
    loadFromHash();
    boot();
  },
  validated(msg) {
    if (msg.report.errors.length > 0 && fromLink) {
      // A link whose config the core refuses: say why, then show the preset.
      fromLink = false;
      showAlert([
        ...msg.report.errors.slice(0, 5).map((e) => `${e.path || 'config'}: ${e.message}.`),
        `Showing the preset “${PRESET_LABELS[state.preset] ?? state.preset}” instead.`,
      ]);
      const keep = { log: state.log, logEst: state.logEst };
      state = presetState(state.preset);
      Object.assign(state, keep);
      controls = new Controls(byId('controls'), state, presets, onEdit);
      controls.render();
      requestRun(true);
      return;
    }
    controls.showReport(msg.report, loopIndex);
    const ids = runConfig().config.loops.map((l) => l.id);
    renderStability(byId('stability'), msg.stability.map((entry: StabilityEntry, k) => ({ id: ids[k] ?? `loop ${k + 1}`, entry })));
    if (msg.report.errors.length > 0) {
      setStatus('invalid', `The configuration has ${msg.report.errors.length} problem(s), marked beside the fields; the plots show the last valid run.`);
      editStarted = null;
    }
  },
  progress(msg) {
    progress.value = msg.totalSteps ? msg.stepsDone / msg.totalSteps : 0;
    statusText.textContent = `Running… t = ${msg.t.toFixed(1)} s of ${msg.tEnd} s`;
  },
  result(msg) {
    fromLink = false;
    lastResult = msg;
    const styles = stylesOf(msg.loops.map((l) => l.id));
    const loops: PlotLoop[] = msg.loops.map((d) => ({ id: d.id, style: styles.get(d.id)!, data: d }));
    plots.update(loops, state.log, state.logEst);
    anim?.setLoops(loops);
    renderMetrics(byId('metrics'), msg.metrics, styles);
    renderLegend(msg, styles);
    renderExports(msg);
    showClaims();
    // uPlot commits its drawing in a microtask; after the next frame's paint every panel is on
    // screen, and only then is the run reported finished (the tests and perf.mjs wait on it).
    requestAnimationFrame(() => setTimeout(() => {
      if (runner.current !== msg.gen) return; // superseded while drawing
      const latency = performance.now() - runAskedAt;
      const diverged = msg.metrics.filter((m) => m.status.state === 'diverged').map((m) => m.id);
      if (diverged.length) statusEl.dataset.diverged = diverged.join(',');
      else delete statusEl.dataset.diverged;
      setStatus('finished', `Finished: ${msg.loops.length} loop(s), ${msg.metrics[0]?.steps ?? 0} steps each, ${(msg.elapsedMs / 1000).toFixed(2)} s in the core${diverged.length ? `; diverged: ${diverged.join(', ')}` : ''}.`);
      statusEl.dataset.run = String(msg.gen);
      statusEl.dataset.latencyMs = latency.toFixed(1);
      statusEl.dataset.coreMs = msg.elapsedMs.toFixed(1);
      statusEl.dataset.workerMs = msg.wallMs.toFixed(1);
    }, 0));
  },
  claims() {
    showClaims();
  },
  error(message, forRun) {
    if (forRun) {
      setStatus('error', `Error: ${message}`);
      editStarted = null;
    } else {
      const root = byId('claims');
      root.dataset.state = 'error';
      root.append(h('p', { class: 'error' }, message));
    }
  },
});

// ------------------------------------------------------------------- page

function panelsMap(): Record<Panel, HTMLElement | null> {
  const out = {} as Record<Panel, HTMLElement | null>;
  for (const p of PANELS) {
    const el = document.querySelector<HTMLElement>(`[data-panel="${p}"]`);
    const shown = !embed || embed.includes(p);
    if (el) el.hidden = !shown;
    out[p] = shown ? el : null;
  }
  return out;
}

function boot(): void {
  document.body.classList.toggle('embed', embed !== null);
  if (embed) document.body.dataset.embed = embed.join(',');
  const panels = panelsMap();
  plots = new Plots(panels, embed !== null);
  if (panels.animation) anim = new Animation(panels.animation, (t) => plots.setTime(t));
  controls = new Controls(byId('controls'), state, presets, onEdit);
  controls.render();
  syncToggles();
  if (!embed && matchMedia('(max-width: 1099px)').matches) byId<HTMLDetailsElement>('controls-details').open = false;
  if (!embed) {
    robust = new Robustness({ base: baseInfo, open: openScenario, changed: writeHash });
    robust.setSettings(linkMap ?? DEFAULT_MAP);
    selectTab(view);
  }
  requestRun(true);
}

/** The Robustness view's base: the Playground's configuration as it is now. */
function baseInfo(): Base {
  let edits = 0;
  try {
    edits = diff(presets[state.preset], state.config).length;
  } catch {
    edits = 0;
  }
  const c = state.config;
  return {
    config: clone(c),
    running: c.loops.filter((_, i) => !state.off.has(i)).map((l) => l.id),
    description: `the Playground’s configuration — preset “${PRESET_LABELS[state.preset] ?? state.preset}”${edits ? ` with ${edits} change(s)` : ', unchanged'}; runs of ${c.integrator.t_end} s at dt = ${c.integrator.dt} s`,
  };
}

/** A map cell's scenario (the core's, only the map's loops) becomes the Playground's configuration. */
function openScenario(s: Scenario): void {
  state.config = s;
  state.off = new Set();
  fromLink = false;
  controls.render();
  selectTab('play');
  byId('results').focus({ preventScroll: true });
  requestRun(true);
}

function reloadFromHash(): void {
  const wasEmbed = embed?.join(',') ?? null;
  loadFromHash();
  // Panels are laid out once; a different embed choice needs a fresh page.
  if ((embed?.join(',') ?? null) !== wasEmbed) {
    location.reload();
    return;
  }
  document.body.classList.toggle('embed', embed !== null);
  controls = new Controls(byId('controls'), state, presets, onEdit);
  controls.render();
  syncToggles();
  robust?.setSettings(linkMap ?? DEFAULT_MAP);
  if (robust) selectTab(view);
  requestRun(true);
}

function syncToggles(): void {
  byId<HTMLInputElement>('log-toggle').checked = state.log;
  byId<HTMLInputElement>('log-est-toggle').checked = state.logEst;
}

window.addEventListener('hashchange', () => {
  if (location.hash !== writtenHash && Object.keys(presets).length > 0) reloadFromHash();
});

// Log toggles only redraw: the run is the same.
for (const [id, key] of [['log-toggle', 'log'], ['log-est-toggle', 'logEst']] as const) {
  byId<HTMLInputElement>(id).addEventListener('change', (e) => {
    state[key] = (e.target as HTMLInputElement).checked;
    writeHash();
    if (lastResult) {
      const styles = stylesOf(lastResult.loops.map((l) => l.id));
      plots.update(lastResult.loops.map((d) => ({ id: d.id, style: styles.get(d.id)!, data: d })), state.log, state.logEst);
    }
  });
}

byId('copy-link').addEventListener('click', () => copy(byId<HTMLInputElement>('share-url'), 'Link copied.'));
byId('copy-embed').addEventListener('click', () => copy(byId<HTMLTextAreaElement>('embed-snippet'), 'Snippet copied.'));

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

// The embed builder: pick panels, get an iframe for a course page.
const embedChoice = new Set<Panel>(['trajectory', 'tracking']);
{
  const box = byId('embed-panels');
  for (const p of PANELS) {
    const id = `embed-${p}`;
    const cb = h('input', { type: 'checkbox', id, checked: embedChoice.has(p) });
    cb.addEventListener('change', () => {
      if (cb.checked) embedChoice.add(p);
      else embedChoice.delete(p);
      updateEmbedSnippet();
    });
    box.append(h('span', { class: 'check' }, cb, h('label', { for: id }, p)));
  }
}

function updateEmbedSnippet(): void {
  if (!state) return;
  const url = new URL(location.href);
  url.hash = linkHash(PANELS.filter((p) => embedChoice.has(p)));
  const title = `rov-sim: ${PRESET_LABELS[state.preset] ?? state.preset}`;
  const snippet = `<iframe src="${url.href}" title="${title.replace(/"/g, '&quot;')}" width="100%" height="560" style="border:0" loading="lazy"></iframe>`;
  byId<HTMLTextAreaElement>('embed-snippet').value = snippet;
}

byId('export-json').addEventListener('click', () => {
  if (!lastResult) return;
  const units: Record<string, string> = {};
  const first = lastResult.loops[0];
  if (first) first.names.forEach((n, i) => (units[n] = first.units[i]));
  downloadJson({
    generator: 'rov-sim playground', core_version: coreVersion, link: location.href, preset: state.preset,
    scenario: lastResult.scenario, metrics: lastResult.metrics, units,
  });
});

document.addEventListener('click', (e) => {
  const b = (e.target as HTMLElement).closest<HTMLButtonElement>('button[data-png]');
  if (!b) return;
  const hd = plots.charts().find((c) => c.name === b.dataset.png);
  if (hd) void downloadPng(hd);
});

// Tabs (WAI-ARIA pattern: arrow keys move, the selected tab alone is in the tab order).
const TABS: Record<View | 'play', string> = { play: 'tab-play', robust: 'tab-robust', about: 'tab-about' };
const tabs = [...document.querySelectorAll<HTMLButtonElement>('[role="tab"]')];

function selectTab(name: View | 'play'): void {
  view = name;
  for (const o of tabs) {
    const on = o.id === TABS[name];
    o.setAttribute('aria-selected', String(on));
    o.tabIndex = on ? 0 : -1;
    byId(o.getAttribute('aria-controls')!).hidden = !on;
  }
  robust?.shown(name === 'robust');
  if (state) writeHash();
}

const tabName = (t: HTMLButtonElement): View | 'play' => (Object.keys(TABS) as (View | 'play')[]).find((k) => TABS[k] === t.id) ?? 'play';
tabs.forEach((t, i) => {
  t.addEventListener('click', () => selectTab(tabName(t)));
  t.addEventListener('keydown', (e) => {
    const d = e.key === 'ArrowRight' ? 1 : e.key === 'ArrowLeft' ? -1 : 0;
    if (d) {
      const next = tabs[(i + d + tabs.length) % tabs.length];
      selectTab(tabName(next));
      next.focus();
      e.preventDefault();
    }
  });
});

byId('controls').addEventListener('submit', (e) => e.preventDefault());
