#!/usr/bin/env python3
"""Checks that the wasm module's bytes do not depend on where the repository lies.

Copies the repository's tracked files (as they are in the work tree) to two directories at
different paths and depths, builds the Node package in each with scripts/wasm.py (each copy
with its own target/ directory, so everything is compiled twice), and compares the sha256
of the .wasm and of the generated JavaScript. `make repro-wasm` runs it; it takes two full
wasm builds (about 5 minutes on 2 cores, more when the machine is busy), so CI does not.

    python3 scripts/repro_wasm.py [--keep]

wasm-opt comes from this checkout's www/node_modules (linked into the copies) when it is
installed, so the copies need no npm install.
"""
import hashlib
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def copy_tree(dest):
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True).stdout.split(b"\0")
    for f in filter(None, files):
        src = ROOT / f.decode()
        if src.is_file():
            (dest / f.decode()).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / f.decode())
    nm = ROOT / "www" / "node_modules"
    if nm.is_dir():
        (dest / "www" / "node_modules").symlink_to(nm)


def build(dest):
    t0 = time.monotonic()
    subprocess.run([sys.executable, "scripts/wasm.py", "nodejs"], cwd=dest, check=True)
    pkg = dest / "tests" / "node" / "pkg"
    digests = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(pkg.iterdir()) if p.is_file()}
    return digests, time.monotonic() - t0


def main():
    keep = "--keep" in sys.argv
    base = Path(tempfile.mkdtemp(prefix="rov-repro-"))
    dirs = [base / "a", base / "elsewhere" / "deeper" / "checkout-b"]
    try:
        results = []
        for d in dirs:
            d.mkdir(parents=True)
            copy_tree(d)
            results.append(build(d))
        (da, ta), (db, tb) = results
        print(f"built in {dirs[0]} ({ta:.0f} s) and {dirs[1]} ({tb:.0f} s)")
        same = True
        for name in sorted(set(da) | set(db)):
            ok = da.get(name) == db.get(name)
            same &= ok
            print(f"  {name:<24} {da.get(name, '-')[:16]}  {db.get(name, '-')[:16]}  {'same' if ok else 'DIFFERENT'}")
        if not same:
            sys.exit("the wasm package depends on the checkout directory")
        print("the wasm package is byte-identical from both checkouts")
    finally:
        if keep:
            print(f"kept {base}")
        else:
            shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main()
