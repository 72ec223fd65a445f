# pushcli: `make demo` and `make test` do all the set-up on a machine with only python3.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# Stamps: reinstall when pyproject.toml changes.
RUNTIME := $(VENV)/.installed
DEV     := $(VENV)/.installed-dev

.DEFAULT_GOAL := help
.PHONY: help demo test test-all lint format bench bench-explore bench-predict bench-push explore clean

help:  ## List the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-14s %s\n", $$1, $$2}'

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(RUNTIME): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	@touch $@

$(DEV): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $@ $(RUNTIME)

demo: $(RUNTIME)  ## Set up, check the configs, ask the model about a push, push the ice tea box to a goal
	$(BIN)/pushcli validate configs
	$(BIN)/pushcli model configs/objects/icetea.yaml --contact -0.045 0.01 --push 0.02 0.0 --force 1.3 0.0
	$(BIN)/pushcli push configs/trials/push-icetea.yaml -o logs/demo-push.mcap
	$(BIN)/pushcli plot logs/demo-push.mcap -o logs/demo-push.png
	@echo
	@echo "demo done: the shipped configs are valid; the table is the model's answer for a push of the"
	@echo "ice tea box 1 cm left of its centre line; the robot then pushed the box to the paper's goal"
	@echo "(0.70, -0.12) m: the log is logs/demo-push.mcap (open it in Foxglove, or:"
	@echo ".venv/bin/pushcli info logs/demo-push.mcap) and its figure (Fig. 11 style) logs/demo-push.png."

test: $(DEV)  ## Set up with dev extras and run the test suite (slow tests excluded)
	$(BIN)/python -m pytest

test-all: $(DEV)  ## Run every test, slow ones included
	$(BIN)/python -m pytest -m ""

lint: $(DEV)  ## ruff check, ruff format --check, mypy
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy pushcli

format: $(DEV)  ## Apply ruff's fixes and formatting
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

bench: $(DEV)  ## Print start-up time and model throughput figures
	$(BIN)/python bench/run.py

explore: $(RUNTIME)  ## Explore the three paper objects; logs and estimate files in logs/explore/
	@mkdir -p logs/explore
	@for name in icetea coffee cereal; do \
	  $(BIN)/pushcli explore configs/trials/explore-$$name.yaml -o logs/explore/$$name.mcap \
	    --estimates-out logs/explore/$$name.estimates.yaml || exit $$?; \
	done
	@echo
	@echo "estimates: logs/explore/{icetea,coffee,cereal}.estimates.yaml (a trial's belief: may point"
	@echo "at one); logs: logs/explore/*.mcap (pushcli plot logs/explore/icetea.mcap draws one)."

bench-explore: $(RUNTIME)  ## Exploration accuracy on 13 objects x 5 seeds, and error vs force noise
	$(BIN)/python bench/explore.py --seeds 5 --noise

bench-predict: $(RUNTIME)  ## Fused and paper predictors against the raw camera; error vs camera rate
	$(BIN)/python bench/predict.py --seeds 4 --rates

bench-push: $(RUNTIME)  ## 200 random pushes of the paper's boxes (Control issue bars), ~10 min
	$(BIN)/python bench/push.py --trials 200

clean:  ## Remove the virtualenv, caches and run outputs
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis build dist *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
	find logs -mindepth 1 ! -name .gitkeep -delete 2>/dev/null || true
