// The single-file build (issue #9): www/dist/rov-sim.html with everything inlined — the JS and
// CSS (vite-plugin-singlefile), both workers (blob: URLs of their inlined bundles,
// core/spawn-inline.ts), the wasm core (gzip by zopfli + base64, core/wasm-module-inline.ts) and the
// boot check. It works opened from file://, uploaded to an LMS, and in an iframe with
// sandbox="allow-scripts" (an opaque origin, where nothing can be fetched). Its CSP keeps the
// served site's spirit: only these exact inline scripts and style run (sha-256 hashes), workers
// only from blob:, wasm may compile, nothing is fetched.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import { gzipAsync } from '@gfx/zopfli';
import { viteSingleFile } from 'vite-plugin-singlefile';

const WWW = join(dirname(fileURLToPath(import.meta.url)), '..');
const CORE = join(WWW, 'src', 'core');
/** @type {Record<string, string>} */
const SWAPS = {
  [join(CORE, 'spawn.ts')]: join(CORE, 'spawn-inline.ts'),
  [join(CORE, 'wasm-module.ts')]: join(CORE, 'wasm-module-inline.ts'),
};
const VIRTUAL = 'virtual:rov-wasm';
const GLUE_URL = "new URL('rov_sim_bg.wasm', import.meta.url)";
/**
 * The weight budget for the single file, gzip-compressed: 300 KiB until issue 23 (which allows
 * a new one). Its features took the file to 321.4 KiB: the wasm core grew 17.8 KB gzip -9
 * (213 962 → 232 182 bytes, scripts/wasm.py --sizes), 15.5 KB of it serde's reader of a run's
 * LoopMetrics (claims 1–4 and the headline read off the run on screen) and 2.7 KB the check;
 * the page ~6 KB (quick strip, headline, claims beside the paper's, tour). Issue 24's world
 * outside the paper's (sensors, actuators, current, pushes, dispersions) grew the core another
 * 47.3 KB gzip -9 (232 182 → 279 531 bytes), 13.7 KB of it the world path's stepping in the six
 * observer × controller pairings and the rest the new sections' reading, checks and presets:
 * the file is 367.9 KiB. The page's real-world
 * section, quick-strip sliders, measured signals, band over seeds and live mode add 10.2 KiB
 * (379.7 KiB with core e80a851, Dec 19 2026). Issue 27 restructures the modules (every view, ≤ 400 KiB).
 * Issue 24.5's seeds per cell in the Robustness view (settings, the cells' share and statistics,
 * the summary's CSV in the core's number form) and the core's third sweep axis take the file
 * from 393 391 to 395 768 bytes (+2 377; on their own, gzip -9: the page's JavaScript +2 213,
 * index.html +66, the core's .wasm +97; from main a126f7c, `cd www && npm run build`, Dec 20
 * 2026), past the 394 240 of 385 KiB: 387 KiB holds it, below issue 27's 400 KiB.
 * The core's held stages (1592c74, 3826fda: between two control samples the RK4 stages skip the
 * law's τ, a second stage function in each of the six observer × controller pairings, for
 * 18.6 % fewer instructions per sampled step) take the file to 398 320 bytes (389.0 KiB, main
 * 1ba41cb, `make site`, Dec 20 2026): 390 KiB holds it, below issue 27's 400 KiB.
 */
export const BUDGET_GZIP = 390 * 1024;
export const OUT = 'rov-sim.html';
/** Bytes of the wasm core, gzip-compressed as inlined (printed beside the file's size). */
let wasmGzip = 0;
/**
 * Zopfli's iterations for the inlined wasm: a gzip stream like any other (the page opens it with
 * DecompressionStream), ~5 % smaller than zlib's level 9 — 11 KB of the file's budget — for
 * ~5 s of build time; more iterations gain a few bytes more.
 */
const ZOPFLI_ITERATIONS = 15;

/**
 * The sources the single file uses instead of the served site's (page and workers): the
 * inlining spawn/wasm modules, the inlined wasm, and a wasm-bindgen glue that never fetches
 * its .wasm (it is always handed the compiled module; its default URL would be inlined too).
 */
/** @returns {import('vite').Plugin} */
export function singleSources() {
  return {
    name: 'rov-single-sources',
    enforce: 'pre',
    async resolveId(source, importer, options) {
      if (source === VIRTUAL) return `\0${VIRTUAL}`;
      if (!importer || !source.startsWith('.')) return null;
      const r = await this.resolve(source, importer, { ...options, skipSelf: true });
      return r && SWAPS[r.id] ? SWAPS[r.id] : null;
    },
    async load(id) {
      if (id !== `\0${VIRTUAL}`) return null;
      const wasm = readFileSync(join(WWW, 'pkg', 'rov_sim_bg.wasm'));
      const gz = Buffer.from(await gzipAsync(wasm, { numiterations: ZOPFLI_ITERATIONS }));
      wasmGzip = gz.length;
      return `export const WASM_GZIP_BASE64 = ${JSON.stringify(gz.toString('base64'))};`;
    },
    transform(code, id) {
      if (!id.replace(/\\/g, '/').endsWith('/pkg/rov_sim.js')) return null;
      if (!code.includes(GLUE_URL))
        this.error(`the wasm-bindgen glue no longer contains ${GLUE_URL}: update build/single-file.ts`);
      return code.replace(
        GLUE_URL,
        "(() => { throw new Error('rov-sim.html hands the core its compiled module'); })()",
      );
    },
  };
}

/** @param {string} text */
const sha256 = (text) => `'sha256-${createHash('sha256').update(text, 'utf8').digest('base64')}'`;

/**
 * The single file leaves the Fair comparison's tuning module out (main.ts): its tab keeps the
 * heading and what the view does, and says where to find it, instead of a form that could not
 * run (and ~0.9 KB of the budget).
 */
export const TUNE_NOTE =
  'The Fair comparison view needs its own tuning module (about 380 KB gzip), which this single file leaves out to stay small. Open the served playground (make play) for it, or run rov-sim tune natively: the results are the same bytes.';

/** @param {string} html */
function withoutTuneForm(html) {
  const start = html.indexOf('<p id="tune-base"');
  const end = start < 0 ? -1 : html.indexOf('</section>', start);
  if (start < 0 || end < 0)
    throw new Error(
      'index.html no longer has the Fair comparison view\'s form (<p id="tune-base"> … </section>): update build/single-file.mjs',
    );
  return `${html.slice(0, start)}<p class="single-file-note" role="note">${TUNE_NOTE}</p>\n  ${html.slice(end)}`;
}

/** Inlines the boot check, then (after vite-plugin-singlefile) adds the CSP and renames. */
/** @returns {import('vite').Plugin} */
function finish() {
  return {
    name: 'rov-single-finish',
    enforce: 'post',
    transformIndexHtml: {
      order: 'post',
      handler: (/** @type {string} */ html) =>
        withoutTuneForm(
          html.replace(
            '<script src="./boot-check.js" defer></script>',
            `<script>${readFileSync(join(WWW, 'public', 'boot-check.js'), 'utf8').trim()}</script>`,
          ),
        ),
    },
    generateBundle: {
      order: 'post',
      handler(_options, bundle) {
        const page = bundle['index.html'];
        if (page?.type !== 'asset') this.error('no index.html to turn into the single file');
        const left = Object.keys(bundle).filter((k) => k !== 'index.html');
        if (left.length) this.error(`not inlined in ${OUT}: ${left.join(', ')}`);
        let html = String(page.source);
        const scripts = [...html.matchAll(/<script\b[^>]*>([\s\S]*?)<\/script>/g)]
          .map((m) => m[1])
          .filter((s) => s.length > 0);
        const styles = [...html.matchAll(/<style\b[^>]*>([\s\S]*?)<\/style>/g)].map((m) => m[1]);
        if (/<script\b[^>]*\bsrc=/.test(html) || /<link\b[^>]*rel="stylesheet"/.test(html))
          this.error(`${OUT} still refers to a script or stylesheet file`);
        const csp = [
          "default-src 'none'",
          `script-src ${scripts.map(sha256).join(' ')} 'wasm-unsafe-eval'`,
          'worker-src blob:',
          `style-src ${styles.map(sha256).join(' ')}`,
          'img-src data: blob:',
          "connect-src 'none'",
          "object-src 'none'",
          "base-uri 'none'",
          "form-action 'none'",
        ].join('; ');
        html = html.replace(
          '<meta charset="utf-8">',
          `<meta charset="utf-8">\n  <meta http-equiv="Content-Security-Policy" content="${csp}">`,
        );
        delete bundle['index.html'];
        this.emitFile({ type: 'asset', fileName: OUT, source: html });
        const raw = Buffer.byteLength(html);
        const gz = gzipSync(html, { level: 9 }).length;
        const kb = (/** @type {number} */ n) => `${(n / 1024).toFixed(1)} KiB`;
        const verdict = gz <= BUDGET_GZIP ? 'within' : 'OVER';
        console.log(
          `\n${OUT}: ${kb(raw)} raw, ${kb(gz)} gzip (level 9): ${verdict} the ${kb(BUDGET_GZIP)} budget (the wasm core: ${kb(wasmGzip)} of it, zopfli-gzipped)`,
        );
      },
    },
  };
}

/** Every plugin of the single-file build, in order. */
/** @returns {import('vite').PluginOption[]} */
export function singleFile() {
  return [singleSources(), viteSingleFile({ removeViteModuleLoader: true }), finish()];
}
