// The single-file build's inlined wasm core (vite.config.ts writes this virtual module).
declare module 'virtual:rov-wasm' {
  /** The core's .wasm, gzip-compressed, base64-encoded. */
  export const WASM_GZIP_BASE64: string;
}
