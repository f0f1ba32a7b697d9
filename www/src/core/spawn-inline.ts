// Where workers come from in the single-file build (www/dist/rov-sim.html, issue #9): each
// worker's bundle is inlined in the page as a string and started from a blob: URL, which works
// from file://, in an LMS upload and in a sandboxed (opaque-origin) iframe, where a worker
// script next to the page cannot be fetched. Same interface as spawn.ts (the build swaps them).
import SimWorker from './sim-worker.ts?worker&inline';
import SweepWorker from './sweep-worker.ts?worker&inline';

export const spawnSimWorker = (name: string): Worker => new SimWorker({ name });

export const spawnSweepWorker = (name: string): Worker => new SweepWorker({ name });
