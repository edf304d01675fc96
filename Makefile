# The lab's two front doors: `make serve` (set up, build, serve on 127.0.0.1) and
# `make test` (the whole suite). Everything missing is installed from the registries.

SHELL := bash
.SHELLFLAGS := -euo pipefail -c
PORT ?= 8080
WASM_TARGET := wasm32-unknown-unknown
# Any RUSTFLAGS in the environment would replace .cargo/config.toml's, so it never reaches cargo.
unexport RUSTFLAGS
# The wasm-bindgen command must match the library version pinned in Cargo.lock exactly.
WASM_BINDGEN_VERSION = $(shell sed -n '/^name = "wasm-bindgen"$$/{n;s/version = "\(.*\)"/\1/p}' Cargo.lock)
WASM_OPT := node_modules/.bin/wasm-opt
TERSER := node_modules/.bin/terser
TSC := node_modules/.bin/tsc
# The gate runs the same property-test cases every time (a red CI must mean a change broke
# something); `make test-native PROPTEST_RNG_SEED=N` explores others, and fuzzing explores more.
export PROPTEST_RNG_SEED ?= 1
PKG := web/pkg
# The exercise module, loaded only by an exercise page (?exercise=).
EXERCISE_PKG := web/pkg-exercise

.PHONY: serve build test tools tools-test wasm cli check test-native test-node test-js test-e2e bench fuzz fixtures clean

serve: build
	@echo "Serving the lab on http://127.0.0.1:$(PORT)/ (Ctrl-C stops)"
	python3 -m http.server --bind 127.0.0.1 $(PORT)

build: tools wasm cli

## --- set-up -----------------------------------------------------------------------------
tools:
	@rustup target list --installed | grep -qx $(WASM_TARGET) || rustup target add $(WASM_TARGET)
	@if [ "$$(wasm-bindgen --version 2>/dev/null | cut -d' ' -f2)" != "$(WASM_BINDGEN_VERSION)" ]; then \
	  echo "Installing wasm-bindgen-cli $(WASM_BINDGEN_VERSION) (takes several minutes once)"; \
	  cargo install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION); fi
	@command -v wasm-pack >/dev/null || { echo "Installing wasm-pack (takes a few minutes once)"; cargo install wasm-pack --locked; }
	@[ -x $(WASM_OPT) ] && [ -x $(TERSER) ] && [ -x $(TSC) ] && [ -d node_modules/playwright-core ] || npm ci --no-fund --no-audit

# Debian's Chromium for the end-to-end tests (never Debian's binaryen: its wasm-opt corrupts the output).
tools-test: tools
	@command -v chromium >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; }

## --- build ------------------------------------------------------------------------------
# wasm-pack builds the module with the wasm-bindgen on PATH (the version pinned in Cargo.lock)
# and never downloads: its own wasm-opt step is off (crates/imucal-wasm/Cargo.toml) and npm's
# binaryen runs after it (Debian's wasm-opt corrupts the output). Then web/pkg/build.js
# names the build by a hash of every file the page loads, so the service worker caches one
# build whole and switches to the next one whole.
wasm:
	@# The lab's module, and the live capture's, which the page fetches when its tab opens.
	wasm-pack --quiet build crates/imucal-wasm --release --target web --no-pack --out-dir ../../$(PKG)
	@# The same module with the PX4 ULog and ArduPilot DataFlash readers and the whole IMU, for the
	@# worker when such a log arrives or the gyroscope tab opens.
	wasm-pack --quiet build crates/imucal-wasm --release --target web --no-pack --out-dir ../../$(PKG) --out-name imucal_wasm_logs -- --features logs,imu
	wasm-pack --quiet build crates/imucal-live-wasm --release --target web --no-pack --out-dir ../../$(PKG)
	wasm-pack --quiet build crates/imucal-exercise-wasm --release --target web --no-pack --out-dir ../../$(EXERCISE_PKG)
	@# wasm-bindgen's generated glue is minified (8.2 → 5.3 KB gzipped); the page's own scripts are served as written.
	for m in $(PKG)/imucal_wasm $(PKG)/imucal_wasm_logs $(PKG)/imucal_live_wasm $(EXERCISE_PKG)/imucal_exercise_wasm; do \
	  $(TERSER) $$m.js --module --compress --mangle --output $$m.js; \
	  $(WASM_OPT) -O3 --strip-producers --strip-target-features --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd $${m}_bg.wasm -o $${m}_bg.wasm; done
	@# The service worker caches FILES when it installs (the first visit) and LATER (the
	@# capture tab's files, the gyroscope tab's, the module with the flight-log readers and
	@# the whole IMU, the exercise panel's
	@# files and the built-in exercises) when a page first
	@# asks for them or on the next visit (web/sw.js). Its own scripts (sw.js, web/sw.js)
	@# name the build but are not cached: the browser keeps them.
	@later="web/tab-live.js web/live-session.js web/live-link.js web/live-view.js web/live-pose.js web/live-gyro.js web/live-files.js web/serial.js web/i18n-live.js web/board.js web/tab-gyro.js web/gyro-view.js web/i18n-gyro.js web/worker-imu.js web/tab-flight.js web/flight-view.js web/i18n-flight.js web/tab-parts.js $(PKG)/imucal_live_wasm.js $(PKG)/imucal_live_wasm_bg.wasm $(PKG)/imucal_wasm_logs.js $(PKG)/imucal_wasm_logs_bg.wasm \
	    $$(ls web/exercise.js web/exercise-spec.js web/exercise-recording.js web/teach.js web/worker-teach.js web/i18n-teach.js web/exercise-form.js web/exercise-draft.js web/i18n-form.js web/exercise-form.css web/exercise.css web/i18n-exercise.js web/exercises/*.json $(EXERCISE_PKG)/*.js $(EXERCISE_PKG)/*.wasm)"; \
	  files=$$(ls index.html sw.js web/*.js web/*.css $(PKG)/*.js $(PKG)/*.wasm | grep -vx '$(PKG)/build.js'); \
	  first=$$(for f in $$files; do [[ " $$(echo $$later) " == *" $$f "* ]] || echo $$f; done); \
	  cached=$$(for f in $$first; do [[ $$f == sw.js || $$f == web/sw.js ]] || echo $$f; done); \
	  id=$$(cat $$first $$later | sha256sum | cut -c1-16); \
	  { echo "// The build the service worker caches, written by make wasm."; \
	    echo "self.BUILD = '$$id';"; \
	    echo "self.FILES = [$$(printf "'%s', " $$cached)];"; \
	    echo "self.LATER = [$$(printf "'%s', " $$later)];"; \
	    echo "// Each file's SHA-256 (its first 16 hex digits, as BUILD): the service worker keeps only these bytes."; \
	    echo "self.SHA256 = {$$(sha256sum $$cached $$later | awk '{printf "\"%s\": \"%s\", ", $$2, substr($$1, 1, 16)}')};"; } > $(PKG)/build.js
	@ls -l $(PKG)/*.wasm $(PKG)/*.js $(EXERCISE_PKG)/*.wasm $(EXERCISE_PKG)/*.js | awk '{print $$5, $$9}'

cli:
	cargo build -p imucal-cli --release
	@echo "calib: target/release/calib"

## --- tests ------------------------------------------------------------------------------
test: tools-test check test-native test-node wasm test-js test-e2e

# The page's JavaScript is checked against the modules' declarations, which make wasm writes
# (web/pkg/*.d.ts, generated from the Rust types), so the check builds the modules first.
check: wasm
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	@# The core's tests are also built for wasm32 (make test-node); lint that build too.
	cargo clippy -p imucal --tests --target $(WASM_TARGET) -- -D warnings
	@# The core stays pure: no wasm-bindgen, web-sys or js-sys among its dependencies.
	@if cargo tree -p imucal -e normal --prefix none | grep -E '^(wasm-bindgen|web-sys|js-sys) '; then \
	  echo "imucal must not depend on wasm-bindgen/web-sys/js-sys"; exit 1; fi
	cargo build -p imucal --target $(WASM_TARGET)
	@# The page's first module is built without the flight-log readers: that build stays clean too.
	cargo clippy -p imucal --no-default-features --target $(WASM_TARGET) -- -D warnings
	@# The module's second build, with the whole IMU (imucal_wasm_logs), and its Node tests.
	cargo clippy -p imucal-wasm --features logs,imu --tests --target $(WASM_TARGET) -- -D warnings
	@# No import cycle in the core, and no folder using one below it (README, Layout).
	python3 .ci/module-deps.py
	@# The page's modules: no import cycle, main.js imported by none, the store free of the DOM.
	python3 .ci/module-deps.py --web
	@# The page's plain JavaScript against the generated declarations (tsconfig.json).
	$(TSC) -p tsconfig.json
	$(TSC) -p web/tsconfig.worker.json

test-native:
	@# With the flight tab's readers in the adapter, so its declarations are checked too.
	cargo test --workspace --features imucal-wasm/logs

# The core's integration tests (crates/imucal/tests: readers, LM, the course's numbers, the
# MINPACK fixtures, the simulator's bits, …) and the adapter's, under wasm-bindgen-test in
# headless Node. Debug builds, measured on 2 shared cores for the core: build about 1 min,
# tests about 1 min; --release runs them in 20 s but builds for 3.5 min (LTO for every test
# binary), and debug keeps the overflow checks. Both crates from a fresh target: under 4 min.
# wasm-pack runs no wasm-opt for tests and uses the wasm-bindgen on PATH (`tools`).
test-node:
	wasm-pack test --node crates/imucal
	wasm-pack test --node crates/imucal-wasm --features imu
	wasm-pack test --node crates/imucal-live-wasm
	wasm-pack test --node crates/imucal-exercise-wasm

test-js:
	node --test tests/js/

# One file at a time, each with its own browser (tests/e2e/helpers.mjs); node's closing
# summary is what CI reads. One file: node --test tests/e2e/acc.test.mjs.
test-e2e: cli
	node --test --test-concurrency=1 tests/e2e/

bench: build
	bash benches/run.sh

# The fuzz targets, one at a time (FUZZING.md); needs the nightly toolchain.
fuzz:
	@command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz
	bash fuzz/run.sh

# Regenerates the committed reference fixtures (needs scipy, numpy, pymavlink, pyulog from PyPI).
fixtures:
	python3 crates/imucal/tests/fixtures/gen_minpack.py
	python3 crates/imucal/tests/fixtures/gen_mavlink.py
	python3 crates/imucal/tests/fixtures/gen_ulog.py
	python3 crates/imucal/tests/fixtures/gen_pyulog_reference.py
	python3 crates/imucal/tests/fixtures/gen_pymavlink_reference.py
	python3 crates/imucal/tests/fixtures/gen_flight.py
	python3 crates/imucal/tests/fixtures/gen_dataflash.py
	python3 crates/imucal/tests/fixtures/gen_mat_reference.py
	python3 crates/imucal/tests/fixtures/gen_allan.py
	python3 crates/imucal/tests/fixtures/gen_mwlog_fixtures.py
	python3 crates/imucal/tests/fixtures/catalogue/gen_catalogue.py
	python3 crates/imucal/tests/fixtures/fuzz/gen_fuzz_fixtures.py

clean:
	cargo clean
	rm -rf $(PKG) $(EXERCISE_PKG)
