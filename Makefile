# capture: make setup | test | demo | lint | bench | paper | pipelines
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
CAPTURE := CI=true $(BIN)/capture
# The installed tool's version: pipeline artifacts are remade when it changes (see VERSION_STAMP).
VERSION_STAMP := $(VENV)/capture-version
DEFAULT_SCENARIO := scenarios/paper_va_5kg.yaml
# Scenarios the whole pipeline runs on (the V-B family is an optimisation study: the arms cannot follow a box
# at 1 m/s through the contact phase).
PIPELINE_SCENARIOS := paper_va_5kg paper_fig7_10kg_004 paper_fig7_10kg_010 fast_fig7_12kg_040 zero_g_free_20kg_030 \
	obstacles_crossing obstacles_gate valkyrie_va_5kg valkyrie_obstacles

.PHONY: setup test demo lint bench paper pipelines schema clean FORCE

# With -j, each target's output is printed in one piece when it finishes (never interleaved).
MAKEFLAGS += --output-sync=target

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

test: setup
	$(BIN)/python -m pytest

demo: setup
	$(CAPTURE) run $(DEFAULT_SCENARIO) -o out/demo

lint: setup
	$(BIN)/ruff check capturecli tests bench tools

paper: setup
	$(CAPTURE) paper -o out/paper

bench: setup
	$(BIN)/python bench/bench_artifacts.py
	$(BIN)/python bench/bench_postcontact.py
	$(BIN)/python bench/bench_feasibility_map.py
	$(BIN)/python bench/bench_precontact.py
	$(BIN)/python bench/bench_contact.py
	$(BIN)/python bench/bench_replay.py
	$(BIN)/python bench/bench_sweep.py
	$(BIN)/python bench/bench_spatial.py

schema: setup
	$(CAPTURE) schema -o schemas

# Rewritten only when the installed version differs from the one it holds, so rules that depend on it rerun
# exactly when the tool changed version.
$(VERSION_STAMP): $(STAMP) FORCE
	@v="$$($(BIN)/python -c 'from importlib.metadata import version; print(version("capturecli"))')"; \
	  [ "$$(cat $@ 2>/dev/null)" = "$$v" ] || echo "$$v" > $@

# One scenario as a pipeline of make targets, each stage depending on the artifacts it reads, so that
# `make -j2 pipelines` (or out/NAME/capture.rrd) runs many scenarios side by side in CI batch jobs.
out/%/post.mcap: scenarios/%.yaml $(VERSION_STAMP)
	@mkdir -p $(@D)
	$(CAPTURE) optimise-postcontact $< -o $@

out/%/pre.mcap: scenarios/%.yaml $(VERSION_STAMP)
	@mkdir -p $(@D)
	$(CAPTURE) plan-precontact $< -o $@

out/%/sim.mcap: scenarios/%.yaml out/%/pre.mcap out/%/post.mcap $(VERSION_STAMP)
	$(CAPTURE) simulate-contact $< --pre out/$*/pre.mcap --post out/$*/post.mcap -o $@

out/%/capture.rrd: out/%/pre.mcap out/%/post.mcap out/%/sim.mcap $(VERSION_STAMP)
	$(CAPTURE) replay out/$*/pre.mcap out/$*/post.mcap out/$*/sim.mcap -o $@

pipelines: $(foreach s,$(PIPELINE_SCENARIOS),out/$(s)/capture.rrd)

.PRECIOUS: out/%/post.mcap out/%/pre.mcap out/%/sim.mcap

clean:
	rm -rf out .pytest_cache .ruff_cache
