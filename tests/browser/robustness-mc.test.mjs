// Issue #24.5 in the Robustness view: a map with N seeds per cell (case1_real, 3 s runs: the
// surge velocity's noise σ × the disturbance scale × 3 seeds). Its spec is the native sweep
// over the two parameters and `seed`; its CSV and its summary over the seeds equal `rov-sim
// sweep` and `rov-sim summary --band` byte for byte; the maps show each cell's share of runs
// within the band on a fixed 0–100 % scale (or the median of a metric), hover gives the share
// and the p5 / median / p95 of the native summary; a click opens the cell's first seed; the link
// carries N and the band; bad settings are named with their range; the real-world fields
// (and the control period) are axes.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  NATIVE,
  currentRun,
  downloadOf,
  launch,
  openPage,
  requirePrerequisites,
  shownMetrics,
  startSite,
  waitFinished,
} from './helpers.mjs';
import { scratchDir } from '../scratch.mjs';

const LOOPS = ['proposed_ftdo', 'proposed_hgdo', 'traditional_bsmc'];
// Viridis from the published polynomial fit, written out again (as robustness.test.mjs does)
// so that the colours are checked independently of the page's code.
const VIRIDIS = [
  [0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
  [0.1050930431085774, 1.404613529898575, 1.384590162594685],
  [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
  [-4.634230498983486, -5.799100973351585, -19.33244095627987],
  [6.228269936347081, 14.17993336680509, 56.69055260068105],
  [4.776384997670288, -13.74514537774601, -65.35303263337234],
  [-5.435455855934631, 4.645852612178535, 26.3124352495832],
];
const viridis = (t) =>
  [0, 1, 2].map((ch) =>
    Math.round(
      255 *
        Math.min(
          1,
          Math.max(
            0,
            VIRIDIS.reduceRight((v, c) => v * t + c[ch], 0),
          ),
        ),
    ),
  );

/** Each cell's colour of a loop's heatmap, in grid order (the first axis slowest). */
function cellColours(p, loop) {
  return p.$eval(`figure.map[data-loop="${loop}"] canvas.heatmap`, (c) => {
    const [left, top, pw, ph] = c.dataset.plot.split(',').map(Number);
    const [nx, ny] = c.dataset.grid.split('x').map(Number);
    const dpr = c.width / c.getBoundingClientRect().width;
    const out = [];
    for (let ix = 0; ix < nx; ix++)
      for (let iy = 0; iy < ny; iy++) {
        const x = Math.round((left + ((ix + 0.5) * pw) / nx) * dpr);
        const y = Math.round((top + ((ny - iy - 0.5) * ph) / ny) * dpr);
        out.push([...c.getContext('2d').getImageData(x, y, 1, 1).data.slice(0, 3)]);
      }
    return out;
  });
}
const b64url = (v) => Buffer.from(JSON.stringify(v), 'utf8').toString('base64url');
const REAL = `#p=case1_real&c=${b64url([['integrator.t_end', 3]])}`;
// x and y tight enough that some seeds of a cell miss (FTDO: 1 of 3 within, case1_real at 3 s).
const BAND = '0.01, 0.01, 0.1';

let site, browser, page, link, csv, summary, spec, dir;

async function openRobust(p) {
  await p.click('#tab-robust');
  await p.waitForSelector('#map-form [data-map="num0"]');
}

async function setField(p, key, value) {
  await p.fill(`[data-map="${key}"]`, String(value));
  await p.press(`[data-map="${key}"]`, 'Enter');
}

async function runMap(p) {
  await p.click('#map-run');
  await p.waitForFunction(() => document.getElementById('map-status').dataset.state === 'finished', null, {
    timeout: 60_000,
    polling: 50,
  });
}

/** Centre of grid cell (ix, iy) of a loop's heatmap, in page coordinates. */
async function cellCentre(p, loop, ix, iy) {
  const canvas = p.locator(`figure.map[data-loop="${loop}"] canvas.heatmap`);
  await canvas.scrollIntoViewIfNeeded();
  const box = await canvas.boundingBox();
  const { plot, grid } = await canvas.evaluate((c) => ({
    plot: c.dataset.plot.split(',').map(Number),
    grid: c.dataset.grid.split('x').map(Number),
  }));
  const [left, top, pw, ph] = plot;
  const [nx, ny] = grid;
  return { x: box.x + left + ((ix + 0.5) * pw) / nx, y: box.y + top + ((ny - iy - 0.5) * ph) / ny };
}

const rowsOf = (text) => {
  const [head, ...lines] = text.trimEnd().split('\n');
  const h = head.split(',');
  return lines.map((l) => Object.fromEntries(l.split(',').map((x, k) => [h[k], x])));
};

function native(args) {
  execFileSync(NATIVE, args, { stdio: ['ignore', 'ignore', 'pipe'] });
}

before(async () => {
  requirePrerequisites();
  site = await startSite();
  browser = await launch();
  page = await openPage(browser.context, site.url + REAL);
  await waitFinished(page);
  await openRobust(page);
  await page.selectOption('[data-map="param0"]', 'sensors.nu.sigma[0]');
  await page.selectOption('[data-map="spacing0"]', 'log');
  for (const [k, v] of [
    ['start0', '1e-4'],
    ['stop0', '1e-2'],
    ['num0', 3],
    ['start1', 0],
    ['stop1', 2],
    ['num1', 2],
    ['seeds', 3],
  ])
    await setField(page, k, v);
  await page.fill('[data-map="band"]', BAND);
  await page.waitForFunction(() =>
    /^3 × 2 × 3 = 18 point\(s\) \(3 seeds per cell\) × 3 loop\(s\) = 54 runs/.test(
      document.getElementById('map-summary').textContent,
    ),
  );
  await page.waitForFunction(() => /[#&]m=.*&view=robust/.test(location.hash));
  link = page.url();
  await runMap(page);
  csv = (await downloadOf(page, '#map-csv')).bytes.toString('utf8');
  summary = (await downloadOf(page, '#map-mc-csv')).bytes.toString('utf8');
  // The same study, written out here rather than read from the page.
  const base = JSON.parse(execFileSync(NATIVE, ['preset', 'case1_real'], { encoding: 'utf8' }));
  base.integrator.t_end = 3;
  spec = {
    base,
    axes: [
      { path: 'sensors.nu.sigma[0]', values: { logspace: { start: 1e-4, stop: 1e-2, num: 3 } } },
      { path: 'disturbance.scale', values: { linspace: { start: 0, stop: 2, num: 2 } } },
      { path: 'seed', values: { linspace: { start: base.seed, stop: base.seed + 2, num: 3 } } },
    ],
    loops: LOOPS,
  };
  dir = scratchDir('rov-mcmap-');
  writeFileSync(join(dir, 'spec.json'), JSON.stringify(spec));
  native(['sweep', '--spec', join(dir, 'spec.json'), '--out', join(dir, 'map.csv'), '--quiet']);
  native([
    'summary',
    '--spec',
    join(dir, 'spec.json'),
    '--rows',
    join(dir, 'map.csv'),
    '--band',
    BAND.replaceAll(' ', ''),
    '--out',
    join(dir, 'summary.csv'),
  ]);
});

after(async () => {
  await browser?.close();
  await site?.close();
});

test('3 seeds per cell: the spec sweeps seed last, and the CSV and the summary are the CLI’s, byte for byte', async () => {
  const pageSpec = JSON.parse((await downloadOf(page, '#map-spec')).bytes.toString('utf8'));
  assert.deepEqual(pageSpec, spec);
  assert.equal(spec.base.seed, 1, 'case1_real’s seed: the cells run seeds 1, 2, 3');
  assert.equal(csv, readFileSync(join(dir, 'map.csv'), 'utf8'));
  assert.equal(rowsOf(csv).length, 18 * 3);
  assert.equal(summary, readFileSync(join(dir, 'summary.csv'), 'utf8'));
  assert.equal(rowsOf(summary).length, 6 * 3, 'one line per cell and loop');
  assert.deepEqual(page.problems, []);
});

test('the maps show each cell’s share within the band on a fixed 0–100 % scale, and hover its runs’ statistics', async () => {
  const lines = rowsOf(summary);
  const shares = lines.map((l) => Number(l.within_band));
  assert.ok(
    shares.some((s) => s > 0 && s < 1),
    `some cells part within the band: ${shares}`,
  );
  await page.selectOption('[data-map="metric"]', 'within_band');
  for (const id of LOOPS) {
    const fig = page.locator(`figure.map[data-loop="${id}"]`);
    await page.waitForFunction(
      (sel) => document.querySelector(sel).dataset.scaleHi === '100',
      `figure.map[data-loop="${id}"]`,
    );
    const ds = await fig.evaluate((f) => ({ ...f.dataset }));
    assert.deepEqual([ds.scaleLo, ds.scaleHi, ds.scaleLog, ds.pending], ['0', '100', 'false', '0']);
    const ours = lines.filter((l) => l.loop === id);
    const lo = 100 * Math.min(...ours.map((l) => Number(l.within_band)));
    assert.ok(Math.abs(Number(ds.lo) - lo) < 1e-9, `${id}: lowest share ${ds.lo} % vs ${lo} %`);
    assert.match(await fig.locator('.map-range').textContent(), /: 0 % dark purple to 100 % yellow\./);
    // Each cell: its share's viridis colour, 0 % dark purple to 100 % yellow.
    (await cellColours(page, id)).forEach((px, c) => {
      const want = viridis(Math.round(255 * Number(ours[c].within_band)) / 255);
      assert.ok(
        px.every((v, k) => Math.abs(v - want[k]) <= 2),
        `${id} cell ${c}: ${px} vs ${want}`,
      );
    });
  }
  // The FTDO loop's cell (σ = 1e-2, a = 2): its share and its runs' statistics, from the summary.
  const line = lines.find(
    (l) => l['sensors.nu.sigma[0]'] === '0.01' && l['disturbance.scale'] === '2.0' && l.loop === 'proposed_ftdo',
  );
  const { x, y } = await cellCentre(page, 'proposed_ftdo', 2, 1);
  await page.mouse.move(x, y);
  const tip = page.locator('figure.map[data-loop="proposed_ftdo"] .map-tip');
  await tip.waitFor({ state: 'visible' });
  const text = await tip.textContent();
  assert.match(text, /^proposed_ftdo, cell 5 of 6, seeds 1–3: .* = 0\.01 m\/s, disturbance scale a = 2\n/);
  const share = Number(
    /within the band \|e\| ≤ 0\.01 m, 0\.01 m, 0\.1 rad: ([\d.]+) % of 3 runs, (\d) diverged/.exec(text)?.[1],
  );
  assert.ok(Math.abs(share - 100 * Number(line.within_band)) < 0.01, `${share} % vs ${line.within_band}`);
  for (const [d, name] of [
    ['x', 'x'],
    ['y', 'y'],
    ['psi', 'ψ'],
  ]) {
    const m = new RegExp(
      `max \\|e\\|, ${name}: median ([-\\d.e]+) \\S+, p5 ([-\\d.e]+) \\S+, p95 ([-\\d.e]+) \\S+ \\(3 finished runs\\)`,
    ).exec(text);
    assert.ok(m, `${name} in ${text}`);
    for (const [k, q] of ['median', 'p5', 'p95'].entries()) {
      const want = Number(line[`max_abs_error_ss_${d}_${q}`]);
      assert.ok(Math.abs(Number(m[k + 1]) - want) / want < 1e-3, `${name} ${q}: ${m[k + 1]} vs ${want}`);
    }
  }
  await page.mouse.move(0, 0);
  // A metric again: each cell shows its runs' median, on a scale over the medians of all maps.
  await page.selectOption('[data-map="metric"]', 'max_abs_error_ss');
  await page.waitForFunction(() => document.querySelector('figure.map').dataset.scaleLog === 'true');
  const medians = lines.map((l) => Number(l.max_abs_error_ss_x_median));
  const ds = await page.locator('figure.map[data-loop="proposed_hgdo"]').evaluate((f) => ({ ...f.dataset }));
  assert.deepEqual([Number(ds.scaleLo), Number(ds.scaleHi)], [Math.min(...medians), Math.max(...medians)]);
  assert.deepEqual(page.problems, []);
});

test('the link carries the seeds per cell and the band, and reopens to the same map and summary', async () => {
  const q = await openPage(browser.context, link);
  await waitFinished(q);
  assert.equal(await q.inputValue('[data-map="seeds"]'), '3');
  assert.equal(await q.inputValue('[data-map="band"]'), BAND);
  assert.equal(await q.inputValue('[data-map="path0"]'), 'sensors.nu.sigma[0]');
  await q.waitForFunction(() => /^3 × 2 × 3 = 18 point/.test(document.getElementById('map-summary').textContent));
  await runMap(q);
  assert.equal((await downloadOf(q, '#map-csv')).bytes.toString('utf8'), csv);
  assert.equal((await downloadOf(q, '#map-mc-csv')).bytes.toString('utf8'), summary);
  assert.deepEqual(q.problems, []);
  await q.close();
});

test('a click opens the cell’s first seed in the Playground, with the map’s numbers for it', async () => {
  const before = await currentRun(page);
  const { x, y } = await cellCentre(page, 'traditional_bsmc', 1, 1);
  await page.mouse.click(x, y);
  await waitFinished(page, before);
  assert.equal(await page.getAttribute('#tab-play', 'aria-selected'), 'true');
  const { scenario } = JSON.parse((await downloadOf(page, '#export-json')).bytes.toString('utf8'));
  assert.equal(scenario.seed, 1);
  assert.equal(scenario.disturbance.scale, 2);
  // Cell 3 (σ = 1e-3, a = 2) is points 9–11; its first seed, point 9.
  const rows = rowsOf(csv).filter((r) => r.index === '9');
  assert.equal(scenario.sensors.nu.sigma[0], Number(rows[0]['sensors.nu.sigma[0]']));
  const shown = await shownMetrics(page);
  for (const r of rows)
    assert.equal(shown[r.loop]['max_abs_error_ss[0]'], String(Number(r.max_abs_error_ss_x)), r.loop);
  assert.deepEqual(page.problems, []);
});

test('bad seeds per cell or band are named with their range; N = 1 is today’s map', async () => {
  const p = await openPage(browser.context, site.url + REAL);
  await waitFinished(p);
  await openRobust(p);
  for (const [n, message] of [
    ['2.5', 'seeds per cell: must be a whole number from 1 to 1000000, got 2.5'],
    ['0', 'seeds per cell: must be a whole number from 1 to 1000000, got 0'],
    ['many', 'seeds per cell: must be a whole number from 1 to 1000000, got many'],
  ]) {
    await setField(p, 'seeds', n);
    await p.waitForFunction((m) => document.getElementById('map-issues').textContent === m, message);
    assert.equal(await p.getAttribute('[data-map="seeds"]', 'aria-invalid'), 'true');
  }
  await p.click('#map-run');
  await p.waitForSelector('#map-status[data-state="error"]');
  assert.match(await p.textContent('#map-status'), /could not run: seeds per cell: must be a whole number/);
  // A seed axis and seeds per cell would sweep the seed twice.
  await setField(p, 'seeds', 2);
  await p.selectOption('[data-map="param1"]', 'seed');
  await p.waitForFunction(
    () => document.getElementById('map-issues').textContent === 'seeds per cell: must be 1 when an axis is seed',
  );
  await p.fill('[data-map="band"]', '0.1, -1');
  assert.equal(await p.getAttribute('[data-map="band"]', 'aria-invalid'), 'true');
  assert.match(
    await p.textContent('[data-map="band"] ~ .error'),
    /^band: one number or three \(m, m, rad\), each > 0, got "0\.1, -1"$/,
  );
  // N = 1: no seed axis; the spec (and so the CSV) is the map without seeds.
  await p.selectOption('[data-map="param1"]', 'disturbance.scale');
  await setField(p, 'seeds', 1);
  await p.waitForFunction(
    () =>
      document.getElementById('map-issues').textContent === '' &&
      /^21 × 21 = 441 point\(s\) × 3/.test(document.getElementById('map-summary').textContent),
  );
  const s = JSON.parse((await downloadOf(p, '#map-spec')).bytes.toString('utf8'));
  assert.deepEqual(
    s.axes.map((a) => a.path),
    ['plant.model_error', 'disturbance.scale'],
  );
  assert.deepEqual(p.problems, []);
  await p.close();
});

test('the real-world settings and the control period are map axes', async () => {
  const p = await openPage(browser.context, site.url + REAL);
  await waitFinished(p);
  await openRobust(p);
  const offered = await p.$$eval('[data-map="param0"] option', (os) => os.map((o) => o.value));
  for (const path of [
    'sensors.eta.sigma[0]',
    'sensors.eta.sigma[2]',
    'sensors.nu.sigma[0]',
    'sensors.nu.sigma[2]',
    'sensors.delay',
    'actuators.limit[0]',
    'actuators.limit[2]',
    'actuators.lag[0]',
    'current.speed',
    'integrator.control_period',
  ])
    assert.ok(offered.includes(path), `${path} is offered`);
  // The control period's range: whole multiples of dt (1 ms) at 3 points, 1, 21, 41 ms.
  await p.selectOption('[data-map="param0"]', 'integrator.control_period');
  await setField(p, 'num0', 3);
  await p.waitForFunction(() => /^3 × 21 = 63 point/.test(document.getElementById('map-summary').textContent));
  assert.equal(await p.textContent('#map-issues'), '');
  assert.deepEqual(
    [await p.inputValue('[data-map="start0"]'), await p.inputValue('[data-map="stop0"]')],
    ['0.001', '0.041'],
  );
  assert.deepEqual(p.problems, []);
  await p.close();
});
