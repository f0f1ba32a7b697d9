import type { Plugin, PluginOption } from 'vite';
export const BUDGET_GZIP: number;
export const OUT: string;
export function singleSources(): Plugin;
export function singleFile(): PluginOption[];
