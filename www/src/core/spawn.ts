// Where workers come from. The served site loads each worker script next to the page (Vite
// bundles them as ES modules); a build that inlines everything (issue #9) replaces these two
// functions with blob-URL workers, and nothing else needs to know.
export const spawnSimWorker = (name: string): Worker =>
  new Worker(new URL('./sim-worker.ts', import.meta.url), { type: 'module', name });

export const spawnSweepWorker = (name: string): Worker =>
  new Worker(new URL('./sweep-worker.ts', import.meta.url), { type: 'module', name });
