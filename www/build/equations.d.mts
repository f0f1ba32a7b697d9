export declare const EQUATIONS: Record<string, [string, [string, string][]]>;
export declare function renderTemplates(): string;
