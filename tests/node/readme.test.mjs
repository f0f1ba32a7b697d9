// The JavaScript snippet in the README runs as printed (from the repository root).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { ROOT } from './helpers.mjs';

test('README JavaScript snippet runs', () => {
  const readme = readFileSync(join(ROOT, 'README.md'), 'utf8');
  const m = readme.match(/<!-- snippet: js-api -->\s*```js\n([\s\S]*?)```/);
  assert.ok(m, 'README.md has a ```js block after <!-- snippet: js-api -->');
  const out = execFileSync(process.execPath, ['-e', m[1]], { cwd: ROOT, encoding: 'utf8' });
  assert.match(out, /proposed_ftdo: max \|e_x\| = \d\.\d+e-\d m/);
  assert.match(out, /loops\[0\]\.observer\.beta1: must be in \(0\.5, 1\), got 1\.5/);
});
