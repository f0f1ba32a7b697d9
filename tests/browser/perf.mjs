#!/usr/bin/env node
// By hand: `node tests/browser/perf.mjs [--runs N]` (after `make site`). In headless Chromium,
// measures (1) the time from a parameter change to the last panel redrawn, Case 1's three
// loops at default settings, and (2) what the page transfers on a cold load: the sum of
// response bytes, and the same gzip-compressed (what a static host serving gzip would send).
import { gzipSync } from 'node:zlib';
import { cpus } from 'node:os';
import { currentRun, launch, openPage, requirePrerequisites, startSite, waitFinished } from './helpers.mjs';

const argRuns = process.argv.indexOf('--runs');
const RUNS = argRuns > 0 ? Number(process.argv[argRuns + 1]) : 7;

requirePrerequisites({ cli: false });
const site = await startSite();
const browser = await launch();
try {
  // ---- transferred size, cold (fresh profile, no cache)
  const page = await openPage(browser.context, null);
  const responses = [];
  page.on('response', (r) => responses.push(r));
  const t0 = Date.now();
  await page.goto(site.url);
  await waitFinished(page);
  const firstRunMs = Date.now() - t0;
  const rows = [];
  for (const r of responses) {
    const body = await r.body().catch(() => Buffer.alloc(0));
    rows.push({ url: new URL(r.url()).pathname, bytes: body.length, gzip: gzipSync(body, { level: 9 }).length, type: r.headers()['content-type'] ?? '' });
  }
  const total = rows.reduce((a, r) => a + r.bytes, 0);
  const totalGz = rows.reduce((a, r) => a + r.gzip, 0);

  console.log(`rov-sim playground perf — headless Chromium, ${cpus()[0]?.model ?? 'cpu'} ×${cpus().length}, Node ${process.version}`);
  console.log('');
  console.log('page weight, cold load');
  console.log(`${'file'.padEnd(44)} ${'bytes'.padStart(9)} ${'gzip -9'.padStart(9)}`);
  for (const r of rows) console.log(`${r.url.slice(-44).padEnd(44)} ${String(r.bytes).padStart(9)} ${String(r.gzip).padStart(9)}`);
  console.log(`${'total (sum of response bytes)'.padEnd(44)} ${String(total).padStart(9)} ${String(totalGz).padStart(9)}`);
  console.log(`transferred: ${(total / 1024).toFixed(1)} KiB as served (uncompressed), ${(totalGz / 1024).toFixed(1)} KiB gzip-estimated, ${rows.length} responses`);
  console.log(`first load to Case 1 drawn: ${firstRunMs} ms`);
  console.log('');

  // ---- parameter change → last panel redrawn
  const input = page.locator('[data-path="loops[0].controller.k2[0]"]');
  await input.evaluate((el) => {
    for (let d = el.closest('details'); d; d = d.parentElement?.closest('details')) d.open = true;
  });
  const inPage = [], outside = [], core = [], worker = [];
  for (let k = 0; k < RUNS + 1; k++) {
    const before = await currentRun(page);
    const start = Date.now();
    await input.fill(String(3 + 0.01 * (k + 1)));
    await input.press('Enter');
    await waitFinished(page, before);
    const wall = Date.now() - start;
    const ds = await page.$eval('#status', (s) => ({ ...s.dataset }));
    if (k === 0) continue; // warm-up (JIT, first chart rebuild)
    inPage.push(Number(ds.latencyMs));
    outside.push(wall);
    core.push(Number(ds.coreMs));
    worker.push(Number(ds.workerMs));
  }
  const stat = (xs) => {
    const s = [...xs].sort((a, b) => a - b);
    return `median ${s[Math.floor(s.length / 2)].toFixed(0)} ms (min ${s[0].toFixed(0)}, max ${s[s.length - 1].toFixed(0)})`;
  };
  console.log(`parameter change → last panel redrawn, Case 1, 3 loops × 100 000 RK4 steps, ${RUNS} runs`);
  console.log(`  in the page (edit event → frame after the last panel drew): ${stat(inPage)}`);
  console.log(`  seen by the test driver (fill + Enter → data-state finished): ${stat(outside)}`);
  console.log(`  of which stepping in the wasm core:                        ${stat(core)}`);
  console.log(`  of which the worker, config in → channels posted:          ${stat(worker)}`);
  if (page.problems.length) {
    console.error('page problems:', page.problems);
    process.exitCode = 1;
  }
} finally {
  await browser.close();
  await site.close();
}
