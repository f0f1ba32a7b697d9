// Starting the wasm core inside a worker, from the module the page compiled (core/wasm-module.ts)
// and posted in the worker's first message. A build that inlines everything (issue #9) only
// changes where the page gets the bytes; nothing here or in the workers needs to know.
import init from '../../pkg/rov_sim.js';

let started: Promise<void> | null = null;

export function startCore(module: WebAssembly.Module): Promise<void> {
  started ??= init({ module_or_path: module }).then(() => undefined);
  return started;
}
