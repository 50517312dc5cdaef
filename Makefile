# Quick start: `make run` and `make test`; both create the virtual environment they need.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1

.PHONY: run test test-all venv clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

EXAMPLE ?= tasks/planar_pick_place.yaml
OUT     ?= out

run: $(STAMP)
	mkdir -p $(OUT)
	$(BIN)/synth run $(EXAMPLE) -o $(OUT)/$(basename $(notdir $(EXAMPLE))).h5 --overwrite
	$(BIN)/synth plot $(OUT)/$(basename $(notdir $(EXAMPLE))).h5 -o $(OUT)/plots
	$(BIN)/synth export-urdf $(OUT)/$(basename $(notdir $(EXAMPLE))).h5 \
	    $$($(BIN)/synth show $(OUT)/$(basename $(notdir $(EXAMPLE))).h5 --format json | \
	       $(BIN)/python -c "import json,sys; print(json.load(sys.stdin)[0]['name'])") \
	    -o $(OUT)/best.urdf

test: $(STAMP)
	$(BIN)/ruff check --select F,E9 synth_cli tests benchmarks
	$(BIN)/python -m pytest -q

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m ''

clean:
	rm -rf $(VENV) build *.egg-info
