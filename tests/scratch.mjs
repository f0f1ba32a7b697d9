// Scratch directories of the Node and browser tests: all under one directory per test process
// (node --test runs each file in its own), removed when the process exits cleanly and kept when
// a test failed, so that a failure's files can still be looked at. Before, a full `make test`
// left ~425 MB of CLI outputs in the temp dir.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

let root = null;

/** A fresh directory `<per-process root>/<prefix>XXXXXX` for one test. */
export function scratchDir(prefix) {
  if (root === null) {
    const dir = mkdtempSync(join(tmpdir(), 'rov-test-'));
    root = dir;
    process.on('exit', (code) => {
      if (code === 0) rmSync(dir, { recursive: true, force: true });
      else process.stderr.write(`scratch files kept for a look: ${dir}\n`);
    });
  }
  return mkdtempSync(join(root, prefix));
}
