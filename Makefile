# Two commands on a fresh machine: `make play` (build and serve the playground) and
# `make test` (every suite: native, Node, browser). Tools are pinned in wasm-pack.toml and
# www/package.json and installed by scripts/wasm.py when missing.

PORT ?= 8080
CARGO ?= cargo
NPM_CI = npm ci --no-audit --no-fund --prefix www

.PHONY: play site wasm-web wasm-node test test-native test-node test-browser screenshots bench bench-wasm compare clean

play: site
	node www/serve.mjs www/dist $(PORT)

site: wasm-web www/node_modules
	cd www && npm run build

wasm-web:
	python3 scripts/wasm.py web

wasm-node:
	python3 scripts/wasm.py nodejs

www/node_modules: www/package.json www/package-lock.json
	$(NPM_CI)
	touch www/node_modules

test: test-native test-node test-browser

test-native:
	$(CARGO) test
	$(CARGO) build --release

test-node: wasm-node
	node --test tests/node/

# Browser tests need the built site, the native CLI (to compare numbers) and Debian's chromium;
# they fail with a clear message if chromium is missing. `node tests/browser/perf.mjs` by hand.
test-browser: site
	$(CARGO) build --release
	node --test tests/browser/

# The README's screenshots (docs/screenshots/): written only here, never by `make test`.
screenshots: site
	ROV_SCREENSHOTS=1 node --test tests/browser/share.test.mjs
	ROV_SCREENSHOTS=1 node tests/browser/robustness-perf.mjs

bench:
	$(CARGO) bench --bench step

bench-wasm: wasm-node wasm-web
	node tests/node/bench.mjs

compare:
	$(CARGO) run --release -- compare --case 1
	$(CARGO) run --release -- compare --case 2

clean:
	$(CARGO) clean
	rm -rf www/dist www/pkg tests/node/pkg www/node_modules
