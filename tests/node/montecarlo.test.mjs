// The Robustness view's Monte Carlo maps (seeds per cell) against the core: its number form
// (csvNumber, www/src/robustness/montecarlo.ts) is the one the core's CSV writes (Rust's ryu)
// over edge values and thousands of random doubles of every magnitude, and its summary of a
// sweep's rows equals `rov-sim summary` of the same rows byte for byte, for a map and a strip
// with seeds, with and without diverged runs, at several bands. The module is bundled from the
// TypeScript sources with rolldown, as tests/node/share-links.test.mjs does.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { NATIVE, ROOT, rov } from './helpers.mjs';
import { scratchDir } from '../scratch.mjs';

async function pageModule() {
  const require = createRequire(join(ROOT, 'www', 'package.json'));
  const { build } = await import(pathToFileURL(require.resolve('rolldown')).href);
  const dir = mkdtempSync(join(tmpdir(), 'rov-mc-'));
  try {
    const entry = join(dir, 'entry.ts');
    writeFileSync(entry, `export * from ${JSON.stringify(join(ROOT, 'www', 'src', 'robustness', 'montecarlo.ts'))};\n`);
    const out = join(dir, 'mc.mjs');
    await build({ input: entry, output: { file: out, format: 'esm' }, logLevel: 'silent' });
    return await import(pathToFileURL(out).href);
  } finally {
    setTimeout(() => rmSync(dir, { recursive: true, force: true }), 0);
  }
}

/** A seeded stream of doubles from random bit patterns (every exponent equally likely), finite only. */
function* randomDoubles(seed, n) {
  let s = seed >>> 0;
  const u32 = () => {
    // xorshift32
    s ^= s << 13;
    s ^= s >>> 17;
    s ^= s << 5;
    return s >>> 0;
  };
  const view = new DataView(new ArrayBuffer(8));
  for (let k = 0; k < n; ) {
    view.setUint32(0, u32());
    view.setUint32(4, u32());
    const x = view.getFloat64(0);
    if (Number.isFinite(x)) {
      k++;
      yield x;
    }
  }
}

test('csvNumber writes every double as the core does (ryu): edge values and 3000 random bit patterns', async () => {
  const { csvNumber } = await pageModule();
  const base = rov.preset('case1');
  base.integrator.t_end = 0.01; // ten steps: the axis values go through the core's CSV line
  const edges = [
    0,
    -0,
    5e-324,
    -5e-324,
    2.2250738585072014e-308,
    1.7976931348623157e308,
    1e-5,
    9.999999999999999e-6,
    1e-4,
    0.1,
    0.3,
    1,
    -1,
    1.5,
    123456.789,
    1e15,
    9999999999999998,
    1e16,
    1e21,
    1e22,
    2 ** 53,
    2 ** 53 + 2,
    1 / 3,
    -2 / 3,
    Math.PI,
    4.35e-7,
    1.2345678901234568e-300,
  ];
  const values = [...edges, ...randomDoubles(20_261_220, 3000)];
  const sw = new rov.Sweep({
    base,
    axes: [{ path: 'initial.eta[0]', values: { list: values } }],
    loops: ['traditional_bsmc'],
  });
  let checked = 0;
  for (let i = 0; i < sw.size; i++) {
    const { rows, csv } = sw.runPoint(i);
    const fields = csv.trimEnd().split(',');
    assert.equal(csvNumber(sw.point(i)[0]), fields[1], `axis value ${sw.point(i)[0]}`);
    checked++;
    // And every metric the run has (values of all sizes, from the core's own arithmetic).
    rows[0].metrics.forEach((m, k) => {
      if (m === null) return;
      assert.equal(csvNumber(m), fields[5 + k], `metric ${k} = ${m}`);
      checked++;
    });
  }
  assert.ok(checked > 3000 + 27, `${checked} numbers checked`);
});

/** A Monte Carlo map as the page runs it: the rows of every point (wasm) and its CSV. */
function runMap(spec) {
  const sw = new rov.Sweep(spec);
  const rows = [];
  let csv = `${sw.csvHeader()}\n`;
  for (let i = 0; i < sw.size; i++) {
    const r = sw.runPoint(i);
    rows.push(r.rows);
    csv += r.csv;
  }
  const ids = new Set(spec.loops ?? spec.base.loops.map((l) => l.id));
  const seeds = spec.axes.at(-1).values.linspace.num;
  return {
    run: {
      spec,
      loops: spec.base.loops.filter((l) => ids.has(l.id)).map((l) => l.id),
      info: { size: sw.size, axisValues: sw.axisValues(), columns: sw.metricColumns(), header: sw.csvHeader() },
      rows,
      seeds,
    },
    csv,
  };
}

test('summaryCsv equals `rov-sim summary` of the same rows, byte for byte (a map and a strip with seeds, several bands)', async () => {
  const { summaryCsv } = await pageModule();
  const base = rov.preset('case1_real');
  base.integrator.t_end = 2;
  base.dispersion = { initial_eta: [0.3, 0.3, 0.1] };
  const seed = { path: 'seed', values: { linspace: { start: 1, stop: 4, num: 4 } } };
  const specs = [
    // σ of the surge velocity × disturbance scale × 4 seeds; the HGDO amplifies the noise.
    {
      base,
      axes: [
        { path: 'sensors.nu.sigma[0]', values: { logspace: { start: 1e-4, stop: 0.1, num: 3 } } },
        { path: 'disturbance.scale', values: { list: [0.5, 2] } },
        seed,
      ],
    },
    // A strip: the divergence bound low enough that some runs of some cells diverge.
    {
      base: { ...base, divergence_bound: 2.2 },
      axes: [{ path: 'loops[*].controller.k2', values: { list: [0.3, 3] } }, seed],
      loops: ['proposed_ftdo', 'traditional_bsmc'],
    },
  ];
  const dir = scratchDir('rov-mc-');
  let diverged = 0;
  let shares = new Set();
  for (const [k, spec] of specs.entries()) {
    const { run, csv } = runMap(spec);
    writeFileSync(join(dir, `spec${k}.json`), JSON.stringify(spec));
    writeFileSync(join(dir, `rows${k}.csv`), csv);
    diverged += run.rows.flat().filter((r) => r.status.state === 'diverged').length;
    for (const band of [
      [0.05, 0.05, 0.05],
      [0.5, 0.4, 0.3],
    ]) {
      const out = join(dir, `summary${k}.csv`);
      execFileSync(
        NATIVE,
        [
          'summary',
          '--spec',
          join(dir, `spec${k}.json`),
          '--rows',
          join(dir, `rows${k}.csv`),
          '--band',
          band.join(','),
          '--out',
          out,
        ],
        { stdio: ['ignore', 'ignore', 'pipe'] },
      );
      const native = readFileSync(out, 'utf8');
      assert.equal(summaryCsv(run, band), native, `spec ${k}, band ${band}`);
      const col = native.split('\n')[0].split(',').indexOf('within_band');
      for (const l of native.trimEnd().split('\n').slice(1)) shares.add(l.split(',')[col]);
    }
  }
  // The cases reach what the summary can say: diverged runs, and shares other than 0 and 1.
  assert.ok(diverged > 0, 'some runs diverged');
  shares = [...shares].map(Number);
  assert.ok(
    shares.some((s) => s > 0 && s < 1),
    `shares: ${shares}`,
  );
});
