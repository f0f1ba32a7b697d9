#!/usr/bin/env python3
"""Build the wasm packages that wasm-pack.toml lists.

Installs what is missing first: the wasm32 target (rustup), the pinned wasm-bindgen CLI and
wasm-pack (cargo install), and npm's binaryen for wasm-opt (npm ci in www/). Nothing is
downloaded from outside the package registries.

    scripts/wasm.py            build every target
    scripts/wasm.py nodejs     build one target (names as in wasm-pack.toml)
    scripts/wasm.py --tools    only install the tools
    scripts/wasm.py --sizes    print the size of each built .wasm (raw and gzip)
"""
import gzip
import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CFG = tomllib.loads((ROOT / "wasm-pack.toml").read_text())
CARGO = tomllib.loads((ROOT / "Cargo.toml").read_text())
CARGO_BIN = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo")) / "bin"
os.environ["PATH"] = f"{CARGO_BIN}{os.pathsep}{os.environ['PATH']}"


def say(msg):
    print(f"[wasm] {msg}", flush=True)


def run(cmd, **kw):
    say("$ " + " ".join(str(c) for c in cmd))
    subprocess.run([str(c) for c in cmd], check=True, **kw)


def version_of(exe):
    path = shutil.which(exe)
    if not path:
        return None
    out = subprocess.run([path, "--version"], capture_output=True, text=True).stdout
    m = re.search(r"(\d+\.\d+\.\d+)", out)
    return m.group(1) if m else None


def ensure_tools():
    want_bg = CFG["tools"]["wasm-bindgen-cli"]
    crate_pin = CARGO["dependencies"]["wasm-bindgen"]["version"]
    if crate_pin != f"={want_bg}":
        sys.exit(f"wasm-pack.toml pins wasm-bindgen-cli {want_bg} but Cargo.toml pins the crate at {crate_pin!r}; make them equal")
    installed = subprocess.run(["rustup", "target", "list", "--installed"], capture_output=True, text=True).stdout.split()
    if "wasm32-unknown-unknown" not in installed:
        run(["rustup", "target", "add", "wasm32-unknown-unknown"])
    for exe, crate, want in [("wasm-bindgen", "wasm-bindgen-cli", want_bg), ("wasm-pack", "wasm-pack", CFG["tools"]["wasm-pack"])]:
        have = version_of(exe)
        if have != want:
            say(f"{exe} is {have or 'missing'}, want {want}: installing with cargo (a few minutes, once)")
            # --locked would fail: the registry mirror lacks some of the newest crates.
            run(["cargo", "install", crate, "--version", want, "--force"])
    if CFG.get("wasm-opt", {}).get("enabled", True) and not wasm_opt().exists():
        run(["npm", "ci", "--no-audit", "--no-fund"], cwd=ROOT / "www")


def wasm_opt():
    return ROOT / "www" / "node_modules" / ".bin" / "wasm-opt"


def reproducible_env():
    """The environment for a wasm build (with CODEGEN_FLAGS) whose bytes do not depend on
    where the repository or CARGO_HOME lie: panic locations embed source paths, so the repository root and CARGO_HOME
    are remapped to fixed names. Only for the wasm32 target (native builds are untouched);
    cargo ignores it if RUSTFLAGS or CARGO_ENCODED_RUSTFLAGS is set, so those are refused."""
    for var in ("RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS"):
        if os.environ.get(var):
            sys.exit(f"{var} is set: it would replace the path remapping that makes the wasm build reproducible; unset it")
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo")).resolve()
    flags = [f"--remap-path-prefix={ROOT}=/rov-sim", f"--remap-path-prefix={cargo_home}=/cargo"]
    for p in (ROOT, cargo_home):
        if " " in str(p):
            sys.exit(f"{p} contains a space, which target rustflags cannot carry; build from a path without one")
    return {**os.environ, "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS": " ".join(flags + CODEGEN_FLAGS)}


# Code generation for the wasm target, chosen by instruction counts of a Case 1 step in Node
# (callgrind, README "Performance"). simd128: LLVM pairs independent f64 operations into
# f64x2 lanes — IEEE-exact lane-wise, so the bits stay those of the scalar code (the parity
# tests check) — in every browser since 2023 (Chrome 91, Firefox 89, Safari 16.4).
CODEGEN_FLAGS = ["-C", "target-feature=+simd128"]


def build(target):
    out = ROOT / target["out-dir"]
    name = target.get("out-name", "rov_sim")
    cmd = ["wasm-pack", "build", "--target", target.get("target", target["name"]), "--out-dir", out, "--out-name", name, "--no-pack"]
    cmd += ["--release" if CFG["build"].get("profile", "release") == "release" else "--dev"]
    cargo_args = target.get("cargo-args", CFG["build"].get("cargo-args", []))
    run(cmd + ["--"] + cargo_args, cwd=ROOT, env=reproducible_env())
    wasm = out / f"{name}_bg.wasm"
    opt = CFG.get("wasm-opt", {})
    if opt.get("enabled", True):
        tmp = wasm.with_suffix(".opt.wasm")
        run([wasm_opt(), *opt.get("args", ["-O3"]), wasm, "-o", tmp])
        tmp.replace(wasm)
    print_size(wasm)


def print_size(wasm):
    raw = wasm.read_bytes()
    gz = gzip.compress(raw, compresslevel=9)
    print(f"{wasm.relative_to(ROOT)}: {len(raw)} bytes raw ({len(raw) / 1024:.0f} KiB), {len(gz)} bytes gzip -9 ({len(gz) / 1024:.0f} KiB)")


def main(args):
    targets = CFG["target"]
    if "--sizes" in args:
        for t in targets:
            for w in (ROOT / t["out-dir"]).glob("*_bg.wasm"):
                print_size(w)
        return
    ensure_tools()
    if "--tools" in args:
        return
    names = [a for a in args if not a.startswith("-")]
    unknown = set(names) - {t["name"] for t in targets}
    if unknown:
        sys.exit(f"unknown target(s) {sorted(unknown)}; wasm-pack.toml lists {[t['name'] for t in targets]}")
    for t in targets:
        if not names or t["name"] in names:
            build(t)


if __name__ == "__main__":
    main(sys.argv[1:])
