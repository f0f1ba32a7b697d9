// Streaming a run (what the page's live plots use): `channelsSince` chunks, concatenated, are
// every channel of the whole run bit for bit, however the run is cut into steps; a loop run
// alone gives the same bits as in the whole scenario (the page runs loops on separate workers).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { rov, firstDifference } from './helpers.mjs';

/** Steps `sim` in chunks of `sizes` (cycled), collecting each loop's channelsSince chunks. */
function stream(sim, sizes) {
  const ids = sim.loopIds();
  const names = ids.map((id) => sim.channelNames(id));
  const got = ids.map((_, k) => names[k].map(() => []));
  const sent = ids.map(() => 0);
  let k = 0;
  for (;;) {
    const state = sim.step(sizes[k++ % sizes.length]).state;
    ids.forEach((id, j) => {
      const len = sim.recordedLength(id);
      const data = sim.channelsSince(id, sent[j]);
      const n = len - sent[j];
      assert.equal(data.length, n * names[j].length, `${id}: channels × new samples`);
      names[j].forEach((_, c) => got[j][c].push(...data.subarray(c * n, (c + 1) * n)));
      sent[j] = len;
    });
    if (state !== 'running') break;
  }
  return { ids, names, got };
}

test('channelsSince chunks concatenate to every channel of the whole run, bit for bit', () => {
  const config = rov.preset('case1');
  config.integrator.t_end = 12;
  const sim = new rov.Simulation(config);
  const { ids, names, got } = stream(sim, [1, 400, 37, 2500, 999]);
  ids.forEach((id, j) => {
    assert.ok(sim.recordedLength(id) > 1000);
    names[j].forEach((ch, c) => {
      const whole = sim.channel(id, ch);
      assert.equal(got[j][c].length, whole.length, `${id}.${ch} length`);
      const at = firstDifference(Float64Array.from(got[j][c]), whole);
      assert.equal(at, -1, `${id}.${ch} differs at sample ${at}`);
    });
  });
  // Nothing new: an empty chunk; past the end: a clear error, not a panic.
  assert.equal(sim.channelsSince(ids[0], sim.recordedLength(ids[0])).length, 0);
  assert.throws(() => sim.channelsSince(ids[0], sim.recordedLength(ids[0]) + 1), /channelsSince: start \(samples recorded so far\) must be a whole number in \[0, \d+\], got \d+/);
  assert.throws(() => sim.channelsSince('nope', 0), /unknown loop "nope"/);
  sim.free();
  const only = rov.Simulation.metricsOnly(config);
  assert.equal(only.recordedLength(ids[0]), 0);
  assert.throws(() => only.channelsSince(ids[0], 0), /metrics only/);
  only.free();
});

test('a loop run alone gives the same bits as in the whole scenario', () => {
  const config = rov.preset('case2');
  config.integrator.t_end = 8;
  const all = new rov.Simulation(config);
  all.run();
  const metrics = all.metrics();
  config.loops.forEach((loop, i) => {
    const one = new rov.Simulation({ ...config, loops: [loop] });
    one.run();
    assert.deepEqual(one.metrics(), [metrics[i]], loop.id);
    for (const ch of one.channelNames(loop.id)) {
      assert.equal(firstDifference(one.channel(loop.id, ch), all.channel(loop.id, ch)), -1, `${loop.id}.${ch}`);
    }
    one.free();
  });
  all.free();
});
