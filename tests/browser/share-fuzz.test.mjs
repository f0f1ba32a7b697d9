// Fuzzing share links in Chromium: random and hostile `#p=…&c=…&…` hashes, seeded and
// reproducible. Most go through the page's own decoder by `hashchange` in one page (a full load
// each would take hours): the URL is set and the event fired synchronously, one case in 25 by a
// real fragment navigation; a few hundred are real loads of a fresh page, embed parameter
// included (a new embed choice reloads the page, so hashchange cases leave `embed` out). The page is driven only through URLs and the DOM (`#status`, `#link-alert`), never
// through its modules. After every case: nothing from the URL became markup (no `[data-pwn]`
// element, `window.__pwned` unset, the alert holds only text and its own button), no prototype
// changed; after every batch: the status settles (not stuck running), and over the whole run:
// no page error, no console error, no unhandled rejection, no failed request. Counts are printed.
//
//   node --test tests/browser/share-fuzz.test.mjs          10⁴ hashchanges + 200 loads (CI)
//   ROV_LINK_FUZZ_CASES=100000 ROV_LINK_FUZZ_LOADS=2000 node --test tests/browser/share-fuzz.test.mjs
//   ROV_LINK_FUZZ_SEED=7 …                                 another seed
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openPage, requirePrerequisites, startSite } from './helpers.mjs';

const CASES = Number(process.env.ROV_LINK_FUZZ_CASES ?? 10_000);
const LOADS = Number(process.env.ROV_LINK_FUZZ_LOADS ?? 200);
const SEED = Number(process.env.ROV_LINK_FUZZ_SEED ?? 20_240_611);
const BATCH = 250;
// One case in this many goes through a real fragment navigation (the rest dispatch the event).
const REAL_EVERY = 25;

/** mulberry32, one generator per case so any case can be regenerated alone. */
function generator(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return { next, int: (n) => Math.floor(next() * n), chance: (p) => next() < p, pick: (xs) => xs[Math.floor(next() * xs.length)] };
}
const caseSeed = (i) => (Math.imul(SEED ^ 0x9e3779b9, 0x85ebca6b) + Math.imul(i + 1, 0xc2b2ae35)) >>> 0;

// Markup that would show itself if any of it were ever parsed as HTML.
const MARKUP = ['<img src=x onerror="window.__pwned=1" data-pwn>', '<b data-pwn>bold</b>', '"><svg data-pwn onload="window.__pwned=1">',
  '</script><script data-pwn>window.__pwned=1</script>', '<iframe data-pwn srcdoc="x"></iframe>', 'javascript:window.__pwned=1',
  '<a data-pwn href="javascript:window.__pwned=1">x</a>', '&lt;b data-pwn&gt;', '<style data-pwn>*{display:none}</style>'];
const STRINGS = [...MARKUP, '', 'x', 'literal', 'active', 'rk4', 'euler', 'circle', 'line', 'ftdo', 'hgdo', 'none', 'proposed',
  'traditional', 'paper', 'sinusoids', 'constant', 'zero', 'NaN', 'Infinity', '\u0000', '\u202e', '😀', 'é'.repeat(50), 'a'.repeat(2000),
  'proposed_ftdo', '__proto__', 'constructor'];
const NUMBERS = [0, -0, 1, -1, 0.5, 2, 0.7, 1.25, 1.5, 7, 1e-3, 2e-3, 5e-324, 1e-300, 1e300, 1.7976931348623157e308, 2 ** 32, 2 ** 53,
  1e21, 0.1, 10, 30, 100, 1e4, 1e7];
const PATHS = ['plant.model_error', 'disturbance.scale', 'integrator.t_end', 'integrator.dt', 'integrator.method',
  'integrator.control_period', 'loops[0].observer.beta1', 'loops[0].observer.k1[1]', 'loops[1].observer.k', 'loops[2].controller.k5',
  'loops[0].controller.compensation', 'loops[0].controller', 'loops[1].observer', 'reference', 'reference.type', 'reference.radius',
  'disturbance', 'name', 'loops[0].id', 'loops[3]', 'loops[7].id', 'loops', 'loops[0]', 'recorder.every', 'metrics.band',
  'divergence_bound', '__proto__.polluted', 'constructor.prototype.polluted', 'loops[0].__proto__.polluted', 'prototype', 'toString',
  'loops[-1]', 'loops[1e3].id', 'a'.repeat(300), '', '.', '..', 'loops[', 'loops[0]]', 'integrator..dt', '[0]', 'loops[0].observer.k1[99]'];
const KEYS = ['__proto__', 'constructor', 'prototype', 'type', 'x', 'polluted', 'toString', 'valueOf', 'k1', 'id', ''];

/** JSON text of a random value; objects are written by hand so that "__proto__" can be a key. */
function jsonValue(r, depth = 0) {
  const k = r.next();
  if (k < 0.35) return JSON.stringify(r.chance(0.7) ? r.pick(NUMBERS) : (r.next() - 0.5) * 10 ** (r.int(30) - 15));
  if (k < 0.6) return JSON.stringify(r.pick(STRINGS));
  if (k < 0.66) return r.pick(['null', 'true', 'false']);
  if (k < 0.8 && depth < 5) return `[${Array.from({ length: r.int(5) }, () => jsonValue(r, depth + 1)).join(',')}]`;
  if (k < 0.95 && depth < 5) return `{${Array.from({ length: r.int(4) }, () => `${JSON.stringify(r.pick(KEYS))}:${jsonValue(r, depth + 1)}`).join(',')}}`;
  return r.pick([() => '['.repeat(300) + ']'.repeat(300), () => `[${'1,'.repeat(5000)}1]`, () => '{"type":"circle","radius":-1}',
    () => '{"type":"ftdo","k1":[1,1,1],"k2":[1,1,1],"beta1":0.7,"beta2":1.25}', () => '{"__proto__":{"polluted":1}}'])();
}

function patchText(r) {
  const entry = () => {
    if (r.chance(0.9)) return `[${JSON.stringify(r.pick(PATHS))},${jsonValue(r)}]`;
    return r.pick(['[]', '["name"]', '[1,2]', '"x"', 'null', '{}', '["name","a","b"]', '[["name"],1]']);
  };
  if (r.chance(0.9)) return `[${Array.from({ length: r.chance(0.02) ? 501 : r.int(6) }, entry).join(',')}]`;
  return jsonValue(r);
}

const b64url = (bytes) => Buffer.from(bytes).toString('base64url');

/** The `c=` or `m=` part: base64url of JSON, or broken in one of the ways links break. */
function encoded(r, text) {
  switch (r.int(12)) {
    case 0: return b64url(Buffer.from(text, 'utf8')).slice(0, -1 - r.int(3)); // truncated
    case 1: { const s = b64url(Buffer.from(text, 'utf8')); const i = r.int(s.length + 1); return s.slice(0, i) + r.pick(['*', '%', '+', '/', '=', '%25', '.', ' ']) + s.slice(i); }
    case 2: return b64url(Uint8Array.from({ length: 1 + r.int(40) }, () => r.int(256))); // not UTF-8, not JSON
    case 3: return r.pick(['', '%', '%%', '%E0%A4%A', '%00', '==', 'A', '-_-_', encodeURIComponent(r.pick(MARKUP))]);
    default: return b64url(Buffer.from(text, 'utf8'));
  }
}

function mapText(r) {
  const axis = () => (r.chance(0.8)
    ? `[${JSON.stringify(r.pick(PATHS))},${JSON.stringify(r.pick(['lin', 'log', 'x']))},${jsonValue(r)},${jsonValue(r)},${jsonValue(r)}]`
    : jsonValue(r));
  const parts = [`"x":${axis()}`, `"y":${r.chance(0.3) ? 'null' : axis()}`];
  for (const [k, v] of [['l', () => jsonValue(r)], ['m', () => JSON.stringify(r.pick(['iae', 'max_abs_error_ss', 'speed', ...MARKUP]))],
    ['d', () => jsonValue(r)], ['s', () => JSON.stringify(r.pick(['shared', 'loop', 'x']))], ['c', () => JSON.stringify(r.pick(['log', 'lin', 1]))],
    [r.pick(KEYS), () => jsonValue(r)]]) if (r.chance(0.3)) parts.push(`${JSON.stringify(k)}:${v()}`);
  return r.chance(0.9) ? `{${parts.join(',')}}` : jsonValue(r);
}

/** A random hash; `embed` only when asked (a new embed choice makes the page reload itself). */
function randomHash(r, { embed }) {
  const parts = [];
  const raw = (s) => (r.chance(0.8) ? encodeURIComponent(s) : s);
  if (r.chance(0.9)) parts.push(`p=${raw(r.chance(0.8) ? r.pick(['case1', 'case2', 'figure_eight', 'line']) : r.pick([...STRINGS, 'case9', 'Case1', ' case1']))}`);
  if (r.chance(0.85)) parts.push(`c=${encoded(r, patchText(r))}`);
  if (r.chance(0.2)) parts.push(`off=${raw(r.pick(['0', '1,2', '9', '0,0,0', 'a', '-1', '99', '1e3', '', ',,', '0,1,2,3,4,5,6,7']))}`);
  if (r.chance(0.2)) parts.push(`log=${raw(r.pick(['1', '0', 'true', '<b data-pwn>']))}`);
  if (r.chance(0.2)) parts.push(`loge=${raw(r.pick(['1', '0', 'yes']))}`);
  if (embed && r.chance(0.4)) parts.push(`embed=${raw(r.pick(['trajectory', 'trajectory,tracking', 'inputs', 'metrics,claims', 'bogus', '<b data-pwn>', ',,', 'animation,stability,estimation']))}`);
  if (r.chance(0.2)) parts.push(`m=${encoded(r, mapText(r))}`);
  if (r.chance(0.15)) parts.push(`view=${raw(r.pick(['robust', 'about', 'play', '', '<b data-pwn>', 'x'.repeat(100)]))}`);
  if (r.chance(0.1)) parts.push(`${raw(r.pick([...KEYS, 'p', 'c', '<b data-pwn>']))}=${raw(r.pick(STRINGS))}`);
  for (let i = parts.length - 1; i > 0; i--) { const j = r.int(i + 1); [parts[i], parts[j]] = [parts[j], parts[i]]; }
  let hash = parts.join(r.chance(0.95) ? '&' : r.pick(['&&', '&amp;', ';', '#']));
  if (r.chance(0.01)) hash += `&c=${'A'.repeat(17_000)}`; // over the length limit
  return `#${hash}`;
}

// The last hash of every batch runs quickly and validly: the status must then settle.
const SETTLE = `#p=case1&c=${b64url(Buffer.from(JSON.stringify([['integrator.t_end', 5]])))}`;

/** In the page: the checks after one case. Returns what is wrong, if anything. */
function pageChecks() {
  const wrong = [];
  if (document.querySelector('[data-pwn]')) wrong.push(`markup from the link in the page: ${document.querySelector('[data-pwn]').outerHTML.slice(0, 80)}`);
  if (window.__pwned !== undefined) wrong.push('script from the link ran');
  if (({}).polluted !== undefined || Object.getOwnPropertyNames(Object.prototype).length !== window.__protoKeys) wrong.push('Object.prototype changed');
  const alert = document.getElementById('link-alert');
  if (!alert) wrong.push('no #link-alert');
  else for (const el of alert.querySelectorAll('*')) if (!['STRONG', 'BUTTON'].includes(el.tagName)) wrong.push(`a ${el.tagName} in the alert`);
  const state = document.getElementById('status')?.dataset.state;
  if (!['loading', 'running', 'finished', 'invalid', 'error'].includes(state)) wrong.push(`status ${state}`);
  const rejected = JSON.parse(sessionStorage.getItem('__fuzzRejections') ?? '[]');
  if (rejected.length) wrong.push(`unhandled rejection: ${rejected[0]}`);
  const errors = JSON.parse(sessionStorage.getItem('__fuzzErrors') ?? '[]');
  if (errors.length) wrong.push(`page error: ${errors[0]}`);
  return wrong;
}

// Installed before the page's own scripts on every load.
function initScript() {
  window.__protoKeys = Object.getOwnPropertyNames(Object.prototype).length;
  // Exceptions of the page's listeners, seen by the case that caused them.
  addEventListener('error', (e) => {
    // Chromium's benign layout notice, not an exception (Playwright does not report it either).
    if (/^ResizeObserver loop/.test(e.message)) return;
    const all = JSON.parse(sessionStorage.getItem('__fuzzErrors') ?? '[]');
    all.push(String(e.message).slice(0, 300));
    sessionStorage.setItem('__fuzzErrors', JSON.stringify(all));
  });
  addEventListener('unhandledrejection', (e) => {
    const all = JSON.parse(sessionStorage.getItem('__fuzzRejections') ?? '[]');
    all.push(String(e.reason?.stack ?? e.reason).slice(0, 300));
    sessionStorage.setItem('__fuzzRejections', JSON.stringify(all));
  });
}

let site, browser;
before(async () => {
  requirePrerequisites({ cli: false });
  site = await startSite();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await site?.close();
});

/** Waits until the status is neither loading nor running; returns the state. */
async function settled(page, timeout = 60_000) {
  await page.waitForFunction(() => !['loading', 'running'].includes(document.getElementById('status')?.dataset.state), null, { timeout, polling: 50 });
  return page.getAttribute('#status', 'data-state');
}

test(`share links: ${CASES} hostile hashes through hashchange and ${LOADS} real loads (seed ${SEED})`, async () => {
  const page = await openPage(browser.context, null);
  await page.addInitScript({ content: `(${initScript})(); window.__fuzzChecks = ${pageChecks};` });
  await page.goto(site.url);
  assert.equal(await settled(page), 'finished');
  // The renderer's main-thread CPU time, a figure that does not depend on the machine's load.
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable', { timeDomain: 'threadTicks' });
  const threadTime = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'ThreadTime').value;
  const cpu0 = await threadTime();
  const t0 = performance.now();
  const stats = { hashchanges: 0, alerts: 0, batches: 0, reloads: 0 };
  for (let start = 0; start < CASES; start += BATCH) {
    const hashes = [];
    for (let i = start; i < Math.min(CASES, start + BATCH); i++) hashes.push(randomHash(generator(caseSeed(i)), { embed: false }));
    // One evaluate per batch; should the page navigate (a restructured page may reload on a
    // link), the batch resumes where it stopped.
    let done = 0;
    while (done < hashes.length) {
      let out;
      try {
        out = await page.evaluate(async ({ hashes, from, every }) => {
          let alerts = 0;
          for (let k = from; k < hashes.length; k++) {
            if (k % every === 0) {
              // The browser's own fragment navigation and event (the page's listener runs first).
              const before = location.href;
              const changed = new Promise((resolve) => addEventListener('hashchange', resolve, { once: true }));
              location.hash = hashes[k];
              if (location.href !== before) await changed;
            } else {
              // The same URL change and event without a trip through the event loop: what the
              // page reads (location.hash) and runs (its hashchange listener) are the same.
              history.replaceState(null, '', hashes[k]);
              dispatchEvent(new HashChangeEvent('hashchange'));
            }
            if (!document.getElementById('link-alert')?.hidden) alerts++;
            const wrong = window.__fuzzChecks();
            if (wrong.length) return { failed: k, wrong, alerts };
            sessionStorage.setItem('__fuzzDone', String(k + 1));
          }
          return { done: hashes.length, alerts };
        }, { hashes, from: done, every: REAL_EVERY });
      } catch (e) {
        if (!/context was destroyed|navigation/i.test(e.message)) throw e;
        stats.reloads++;
        await page.waitForLoadState('load');
        done = Number(await page.evaluate(() => sessionStorage.getItem('__fuzzDone') ?? '0')) - start;
        continue;
      }
      if (out.failed !== undefined) {
        assert.fail(`hash case ${start + out.failed} (ROV_LINK_FUZZ_SEED=${SEED}): ${hashes[out.failed].slice(0, 300)}\n${out.wrong.join('\n')}`);
      }
      stats.alerts += out.alerts;
      done = out.done;
    }
    stats.hashchanges += hashes.length;
    await page.evaluate((h) => { location.hash = h; }, SETTLE);
    const state = await settled(page);
    assert.equal(state, 'finished', `after batch ${stats.batches}: the status is ${state}`);
    stats.batches++;
    assert.deepEqual(page.problems, [], `after batch ${stats.batches}`);
  }
  const t1 = performance.now();
  const cpu = await threadTime() - cpu0;
  await cdp.detach();
  // Real loads: a fresh document for each link (embed included), checked once it has read the
  // link, and every tenth until its run has settled.
  for (let i = 0; i < LOADS; i++) {
    const hash = randomHash(generator(caseSeed(1e9 + i)), { embed: true });
    await page.goto('about:blank'); // else a link differing only in its hash would not load
    await page.goto(site.url + hash);
    await page.waitForFunction(() => document.getElementById('status')?.dataset.state !== 'loading' || document.getElementById('link-alert')?.hidden === false, null, { timeout: 30_000, polling: 20 });
    if (i % 10 === 9) await settled(page);
    const wrong = await page.evaluate(() => window.__fuzzChecks());
    assert.deepEqual(wrong, [], `load ${i}: ${hash.slice(0, 300)}`);
  }
  // Leaving a page while it still fetches (a worker of the map view) aborts that request:
  // the test's doing, not the page's.
  assert.deepEqual(page.problems.filter((p) => !/^request failed: .* net::ERR_ABORTED$/.test(p)), []);
  const t2 = performance.now();
  console.log(`share-link fuzz (seed ${SEED}): ${stats.hashchanges} hashes through hashchange in ${((t1 - t0) / 1000).toFixed(1)} s `
    + `(${(cpu / stats.hashchanges * 1000).toFixed(1)} ms of the renderer's main-thread CPU each; ${stats.alerts} showed the link alert, `
    + `${stats.reloads} page reloads, ${stats.batches} batches settled), `
    + `${LOADS} real loads in ${((t2 - t1) / 1000).toFixed(1)} s; no page error, no unhandled rejection, no markup from a link`);
  await page.close();
});
