// Wiring only: the link → the Playground's state and the Robustness map; the worker's answers
// → the Playground; the state → the link; which view, which embed.
import './style.css';
import type { Scenario } from '../pkg/rov_sim.js';
import { Runner } from './core/runner';
import { markEmbed, panelElements } from './embed/layout';
import { PRESET_LABELS } from './playground/controls/form';
import { Playground, presetState } from './playground/playground';
import { ShareBox } from './playground/share-box';
import { compactMap, DEFAULT_MAP, parseMap, type MapSettings } from './robustness/map-settings';
import { Robustness, type Base } from './robustness/robustness';
import { hideAlert, sentence, showAlert } from './shared/alert';
import { byId, h } from './shared/dom';
import { clone } from './shared/paths';
import { applyPatch, decodeLink, diff, encodeLink, type Panel, type View } from './shared/share';
import { Tabs, type TabName } from './shared/tabs';

const DEFAULT_PRESET = 'case1';

let presets: Record<string, Scenario> = {};
let coreVersion = '';
let play: Playground | null = null;
let embed: Panel[] | null = null;
let writtenHash = '';
let robust: Robustness | null = null;
let linkMap: MapSettings | null = null; // map settings of the link, until the view exists
let view: View | 'play' = 'play';

const tabs = new Tabs((name: TabName) => {
  view = name;
  robust?.shown(name === 'robust');
  if (play?.state) writeHash();
});

// ------------------------------------------------------------------- links

/** Reads the location hash; anything wrong is shown and the preset is used instead. */
function loadFromHash(): { state: ReturnType<typeof presetState>; fromLink: boolean } {
  const { state: link, problems, mapProblem } = decodeLink(location.hash, Object.keys(presets), DEFAULT_PRESET, parseMap);
  embed = link.embed;
  linkMap = link.map as MapSettings | null;
  view = link.view ?? 'play';
  let next = presetState(presets, link.preset);
  next.log = link.log;
  next.logEst = link.logEst;
  const fatal = problems.filter((p) => !p.startsWith('unknown link parameter') && !p.startsWith('unknown embed'));
  if (fatal.length === 0) {
    try {
      next.config = applyPatch(presets[link.preset], link.patch);
      next.off = new Set(link.off.filter((i) => i < next.config.loops.length));
    } catch (e) {
      fatal.push(`the configuration in the link does not fit preset “${link.preset}” (${e instanceof Error ? e.message : String(e)})`);
      next = presetState(presets, link.preset);
      next.log = link.log;
      next.logEst = link.logEst;
    }
  }
  const all = [...problems.filter((p) => !fatal.includes(p)), ...fatal];
  const lines = all.map(sentence);
  if (fatal.length) lines.push(`Showing the preset “${PRESET_LABELS[next.preset] ?? next.preset}” instead.`);
  if (mapProblem) lines.push(`${mapProblem[0].toUpperCase()}${mapProblem.slice(1)}; showing the default map settings instead.`);
  if (lines.length > 0) showAlert(lines);
  else hideAlert();
  return { state: next, fromLink: fatal.length === 0 && (link.patch.length > 0 || link.off.length > 0) };
}

function linkHash(forEmbed: Panel[] | null = embed): string {
  const state = play!.state;
  let patch: [string, unknown][] = [];
  try {
    patch = diff(presets[state.preset], state.config);
  } catch {
    patch = [];
  }
  // The map and the tab belong to the full page, not to embeds.
  const full = forEmbed === null;
  const map = full ? robust?.settings ?? linkMap : null;
  return '#' + encodeLink({
    preset: state.preset, patch, off: [...state.off].sort(), log: state.log, logEst: state.logEst, embed: forEmbed,
    map: map ? compactMap(map) : null, view: full && view !== 'play' ? view : null,
  });
}

const shareBox = new ShareBox((panels) => {
  const url = new URL(location.href);
  url.hash = linkHash(panels);
  return url.href;
}, () => `rov-sim: ${PRESET_LABELS[play!.state.preset] ?? play!.state.preset}`);

function writeHash(): void {
  const hash = linkHash();
  writtenHash = hash;
  if (location.hash !== hash) history.replaceState(null, '', hash);
  const full = new URL(location.href);
  full.hash = linkHash(null);
  byId<HTMLAnchorElement>('open-full').href = full.href;
  shareBox.update();
}

// ------------------------------------------------------------------- boot

/** The Robustness view's base: the Playground's configuration as it is now. */
function baseInfo(): Base {
  const state = play!.state;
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

function boot(first: { state: ReturnType<typeof presetState>; fromLink: boolean }): void {
  markEmbed(embed);
  play = new Playground(runner, presets, panelElements(embed), embed !== null, {
    changed: () => {
      writeHash();
      robust?.baseChanged();
    },
    coreVersion: () => coreVersion,
  });
  play.state = first.state;
  if (!embed && matchMedia('(max-width: 1099px)').matches) byId<HTMLDetailsElement>('controls-details').open = false;
  if (!embed) {
    robust = new Robustness({
      base: baseInfo,
      open: (s) => {
        tabs.select('play');
        play!.openScenario(s);
      },
      changed: writeHash,
    });
    robust.setSettings(linkMap ?? DEFAULT_MAP);
    tabs.select(view);
  }
  play.load(first.state, first.fromLink);
}

function reloadFromHash(): void {
  const wasEmbed = embed?.join(',') ?? null;
  const next = loadFromHash();
  // Panels are laid out once; a different embed choice needs a fresh page.
  if ((embed?.join(',') ?? null) !== wasEmbed) {
    location.reload();
    return;
  }
  document.body.classList.toggle('embed', embed !== null);
  play!.state = next.state;
  robust?.setSettings(linkMap ?? DEFAULT_MAP);
  if (robust) tabs.select(view);
  play!.load(next.state, next.fromLink);
}

const runner = new Runner({
  ready(version, all) {
    presets = all;
    coreVersion = version;
    byId('about-version').textContent = `Core version ${version}.`;
    boot(loadFromHash());
  },
  validated: (msg) => play?.validated(msg),
  progress: (msg) => play?.progressed(msg),
  result: (msg) => play?.result(msg),
  claims: () => play?.showClaims(),
  error: (message, forRun) => {
    if (play) play.failed(message, forRun);
    else {
      // Before the core is ready (it could not start): said where the claims would be.
      const root = byId('claims');
      root.dataset.state = 'error';
      root.append(h('p', { class: 'error' }, message));
    }
  },
});

window.addEventListener('hashchange', () => {
  if (location.hash !== writtenHash && Object.keys(presets).length > 0) reloadFromHash();
});
