# The ways in: `make run` starts the system, `make test` checks it. Both build the venv first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# The web viewer's port for `make run` (`make run VIEWER_PORT=8090`); the next free one if taken.
VIEWER_PORT ?= 8080

.PHONY: venv system-deps test-deps run test test-browser lint typecheck pytest bench soak launch-upstream clean

# Debian packages: offscreen rendering (EGL on Mesa, OSMesa) for every run; a browser and a
# virtual display for the viewer's tests, and ffprobe (ffmpeg) to check datasets' videos.
# Installed where missing when root, else the apt-get line is printed.
SYSTEM_PACKAGES := libegl1 libgl1-mesa-dri libosmesa6
TEST_PACKAGES := chromium xvfb ffmpeg
define apt_install
	@missing=""; command -v dpkg >/dev/null || exit 0; \
	for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	[ -z "$$missing" ] && exit 0; \
	if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	else echo "missing system packages:$$missing; install with: sudo apt-get install -y$$missing"; fi
endef

system-deps:
	$(call apt_install,$(SYSTEM_PACKAGES))

test-deps:
	$(call apt_install,$(TEST_PACKAGES))

venv: system-deps $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

# Both arms, the world, and the web viewer on VIEWER_PORT (its address is printed); the arms
# wave once.
run: venv
	$(BIN)/ar4sim launch annin_ar4_multi_arm viewer.launch.py demo_motion:=true \
	  viewer_port:=$(VIEWER_PORT)

lint: venv
	$(BIN)/ruff check src tests bench

typecheck: venv
	$(BIN)/mypy

pytest: venv test-deps
	$(BIN)/pytest -q

test: lint typecheck pytest

# The viewer's checks in chromium (about two minutes), left out of `make test`; one JSON line.
test-browser: venv test-deps
	$(BIN)/python bench/browser.py

# Every benchmark prints one JSON line; system_rig.py, arm_client.py and the plugin are helpers,
# launch_upstream.py needs a checkout and soak.py runs half an hour (their own targets, below).
BENCH_HELPERS := bench/system_rig.py bench/arm_client.py bench/launch_upstream_plugin.py \
  bench/launch_upstream.py bench/soak.py
bench: venv test-deps
	for b in $(filter-out $(BENCH_HELPERS),$(wildcard bench/*.py)); do $(BIN)/python $$b; done

# The dual-arm system at full speed with both arms moving and a recorder, for SOAK_MINUTES
# (default 30): memory, threads and speed at the start and the end, one JSON line.
SOAK_MINUTES ?= 30
soak: venv test-deps
	$(BIN)/python bench/soak.py --minutes $(SOAK_MINUTES)

# ros2/launch's own test suites against ar4sim, from a checkout of its jazzy branch:
#   make launch-upstream LAUNCH_CHECKOUT=../launch
launch-upstream: venv
	$(BIN)/python bench/launch_upstream.py $(LAUNCH_CHECKOUT)

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
