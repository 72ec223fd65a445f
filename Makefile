# pushcli: `make demo` and `make test` do all the set-up on a machine with only python3.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# Stamps: reinstall when pyproject.toml or the lock changes.
RUNTIME := $(VENV)/.installed
DEV     := $(VENV)/.installed-dev
# Every install of make's (pip, the build backend, pushcli's dependencies and dev tools) takes the
# versions pinned in constraints.txt, so a fresh clone gets what the tests last passed with.
LOCK    := constraints.txt
PINNED  := PIP_CONSTRAINT=$(abspath $(LOCK))

.DEFAULT_GOAL := help
.PHONY: help demo test test-all test-latest lock lint format docs bench bench-gym bench-explore bench-predict bench-push bench-real bench-adapt bench-spread bench-spread-model bench-fit bench-real-quick bench-reference bench-heldout bench-import-checks bench-gym-expert bench-gym-rates readme explore clean \
	sweep-push sweep-camera sweep-beliefs figures

help:  ## List the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-14s %s\n", $$1, $$2}'

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(PINNED) $(BIN)/python -m pip install --quiet --upgrade pip

$(RUNTIME): pyproject.toml $(LOCK) | $(BIN)/python
	$(PINNED) $(BIN)/python -m pip install --quiet -e .
	@touch $@

$(DEV): pyproject.toml $(LOCK) | $(BIN)/python
	$(PINNED) $(BIN)/python -m pip install --quiet -e '.[dev,cluster,data,gym]'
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

# The newest releases pyproject.toml admits, in a virtualenv of their own, without the lock: what a
# user's `pip install pushcli` gets today. Prints which pins are behind, then tests and type-checks.
LATEST := .venv-latest

test-latest:  ## Run the tests and mypy against the newest releases (not the lock), to see drift early
	rm -rf $(LATEST)
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install --quiet --upgrade pip
	$(LATEST)/bin/python -m pip install --quiet --upgrade -e '.[dev,cluster,data,gym]'
	@$(LATEST)/bin/python -m pip freeze --exclude pushcli --exclude-editable | sort > $(LATEST)/versions.txt
	@grep -v '^#' $(LOCK) | sort | comm -13 - $(LATEST)/versions.txt | sed 's/^/newer than the lock: /' || true
	$(LATEST)/bin/python -m pytest -p no:cacheprovider
	$(LATEST)/bin/mypy --cache-dir $(LATEST)/.mypy_cache pushcli

# constraints.txt anew from the newest releases (a throw-away virtualenv); then run make test and lint.
lock:  ## Refresh constraints.txt, the dev/test lock, from the newest releases pyproject.toml admits
	rm -rf .venv-lock
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/python -m pip install --quiet --upgrade pip setuptools
	.venv-lock/bin/python -m pip install --quiet '.[dev,cluster,data,gym]'
	{ sed -n '/^#/p' $(LOCK); .venv-lock/bin/python -m pip freeze --all --exclude pushcli | sort; } > $(LOCK).new
	mv $(LOCK).new $(LOCK)
	rm -rf .venv-lock build
	@echo "$(LOCK) refreshed; run make test lint, and commit it with what they needed"

lint: $(DEV)  ## ruff check, ruff format --check, mypy
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy pushcli

format: $(DEV)  ## Apply ruff's fixes and formatting
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

# docs/config.md's tables (type, default, constraint of every key) from the validation code; the
# units and meanings written there are kept. tests/test_docs.py fails when they are out of date.
docs: $(RUNTIME)  ## Regenerate the config reference's tables in docs/config.md from the code
	$(BIN)/python -m pushcli.config.reference docs/config.md

# The Push-T peer (gym-pusht) in a virtualenv of its own: it pins pymunk 6, pushcli needs 7.
PEER := .venv-pusht/bin/python

$(PEER):
	$(PYTHON) -m venv .venv-pusht
	$(PEER) -m pip install --quiet gym-pusht

# BEFORE=REV also times the code of a git revision (a worktree), e.g. BEFORE=db8b9e3: before the Fast core issue.
bench: $(DEV) $(PEER)  ## Start-up, model throughput, real-time factors side by side with the Push-T peer (BEFORE=REV); bench/results/speed.md, gym.md
	$(BIN)/python bench/side.py --peer $(PEER) --startup $(if $(BEFORE),--before $(BEFORE))
	$(BIN)/python bench/gym.py --peer $(PEER) --results

bench-gym: $(DEV) $(PEER)  ## The Gymnasium env's steps/s side by side with gym-pusht's, and vectorised on 8 workers (~3 min); bench/results/gym.md
	$(BIN)/python bench/gym.py --peer $(PEER) --results

explore: $(RUNTIME)  ## Explore the three paper objects; logs and estimate files in logs/explore/
	@mkdir -p logs/explore
	@for name in icetea coffee cereal; do \
	  $(BIN)/pushcli explore configs/trials/explore-$$name.yaml -o logs/explore/$$name.mcap \
	    --estimates-out logs/explore/$$name.estimates.yaml || exit $$?; \
	done
	@echo
	@echo "estimates: logs/explore/{icetea,coffee,cereal}.estimates.yaml (a trial's belief: may point"
	@echo "at one); logs: logs/explore/*.mcap (pushcli plot logs/explore/icetea.mcap draws one)."

# Seeds 0-4 are SYSTEMATIC's (robot/estimators.py): their table is its measurement; 5-9 are scored apart from it.
bench-explore: $(RUNTIME)  ## Exploration accuracy, std coverage and SYSTEMATIC on 14 objects x 10 seeds, error vs force noise; bench/results/explore.md
	$(BIN)/python bench/explore.py --seeds 10 --noise

bench-predict: $(RUNTIME)  ## Fused and paper predictors against the raw camera; error vs camera rate; bench/results/predict.md
	$(BIN)/python bench/predict.py --seeds 4 --rates

# The MIT push dataset (README, Real pushes): a folder with plywood-rect1/{train,val}/ and abs/train/.
DATA ?= ../shared/data/mit-push

bench-real: $(DEV)  ## Real pushes: fit, then predict held-out pushes of the MIT push dataset (DATA=folder; ~25 min)
	$(BIN)/python bench/real.py --data $(DATA) --figures figures

bench-adapt: $(DEV)  ## The fused filter adapting the finger friction, on real pushes (DATA=folder) and simulated friction changes; bench/results/real-adapt.md
	$(BIN)/python bench/adapt.py --data $(DATA)

bench-spread: $(DEV)  ## Real pushes: coverage and CRPS of replay --spread's intervals on held-out pushes (DATA=folder; ~30 min)
	$(BIN)/python bench/spread.py --data $(DATA)

bench-spread-model: $(DEV)  ## Real pushes: model --spread's straight push against replay --spread of the same push (DATA=folder; ~1 min)
	$(BIN)/python bench/spread_model.py --data $(DATA)

bench-fit: $(DEV)  ## The fit's starting points on each shipped set, and its values under each BLAS kernel (DATA=folder); bench/results/fit.md
	$(BIN)/python bench/fitcheck.py --data $(DATA)

bench-real-quick: $(DEV)  ## What import finds in the dataset, and README's real-push example (import, fit, replay) as a user runs it
	$(BIN)/python bench/real.py --data $(DATA) --quick

bench-import-checks: $(DEV)  ## What the import checks drop on every push of the dataset (DATA=folder; ~2 min); bench/results/import-checks.md
	$(BIN)/python bench/glitches.py --data $(DATA)

bench-reference: $(DEV)  ## Real pushes, push by push, against an independent reference model (DATA=folder; ~1 min); bench/results/real-reference.md
	$(BIN)/python bench/real_reference.py --data $(DATA)

bench-heldout: $(DEV)  ## Real pushes held out: each plywood rect1 push predicted by a fit on the other 31 (DATA=folder; ~12 min); bench/results/real-heldout.md
	$(BIN)/python bench/heldout.py --data $(DATA)

bench-gym-expert: $(DEV)  ## The Gymnasium environment's expert on 90 held-out episodes, and a random policy (~1 min); bench/results/gym-expert.md
	$(BIN)/python bench/gym_expert.py --results bench/results/gym-expert.md

# Which physics rate the Gymnasium environment can run at: every case of tests/sim/test_oracle.py and
# the shipped push with each held-out object at 600-120 Hz, and the env's speed at each (docs/gym-rates.md).
bench-gym-rates: $(DEV)  ## The oracle cases, pushes and env speed at physics rates 600-120 Hz (~6 min); bench/results/gym-rates.md
	$(BIN)/python bench/gym_rates.py --results

readme: $(RUNTIME)  ## Run README's console examples, then copy bench/results/ files into README.md and docs/
	$(BIN)/python bench/console.py
	$(BIN)/python bench/readme.py

bench-push: $(RUNTIME)  ## Random pushes in README's six conditions (1090 trials, Control issue bars; ~1 h); bench/results/push.md
	$(BIN)/python bench/push.py --conditions all

# Sweeps: each into its own folder under logs/sweeps/, resumed when run again (a finished sweep just
# reports); delete the folder to run it afresh. `pushcli report DIR` prints the table again.
SWEEPS := logs/sweeps

sweep-push: $(RUNTIME)  ## The Control issue's 200 random pushes as a sweep (~9 min); logs/sweeps/push-random/
	$(BIN)/pushcli sweep configs/sweeps/push-random.yaml -o $(SWEEPS)/push-random --resume
	$(BIN)/pushcli report $(SWEEPS)/push-random

sweep-camera: $(RUNTIME)  ## Prediction error against the camera's rate, fused and paper predictors (~1 min)
	$(BIN)/pushcli sweep configs/sweeps/predict-camera.yaml -o $(SWEEPS)/predict-camera --resume
	$(BIN)/pushcli report $(SWEEPS)/predict-camera --by predictor.type

sweep-beliefs: $(RUNTIME)  ## Push success against a wrong belief of m_max / f_max, 1/3 to 3x (~3 min)
	$(BIN)/pushcli sweep configs/sweeps/push-beliefs.yaml -o $(SWEEPS)/push-beliefs --resume
	$(BIN)/pushcli report $(SWEEPS)/push-beliefs

FIG := logs/figures
POKE := 'perturbations=[{time: 10.0, impulse: [0.0, 0.1], point: [0.02, 0.0]}]'

figures: $(RUNTIME)  ## Fig. 4, 6 and 11 analogues into figures/: single runs and sweeps (~3 min)
	@mkdir -p figures $(FIG)
	$(BIN)/pushcli simulate configs/trials/predict-icetea.yaml -o $(FIG)/fig4-sliding.mcap
	$(BIN)/pushcli plot $(FIG)/fig4-sliding.mcap -o figures/fig4-sliding.png
	$(BIN)/pushcli predict configs/trials/predict-icetea.yaml --set robot.sensors.camera.rate=1 -o $(FIG)/fig6a-camera-1hz.mcap
	$(BIN)/pushcli plot $(FIG)/fig6a-camera-1hz.mcap -o figures/fig6a-camera-1hz.png
	$(BIN)/pushcli predict configs/trials/predict-icetea.yaml -o $(FIG)/fig6c-camera-15hz.mcap
	$(BIN)/pushcli plot $(FIG)/fig6c-camera-15hz.mcap -o figures/fig6c-camera-15hz.png
	$(BIN)/pushcli sweep configs/sweeps/predict-camera.yaml -o $(SWEEPS)/predict-camera --resume
	$(BIN)/pushcli report $(SWEEPS)/predict-camera --by predictor.type -o figures/fig6-camera-rate.png
	$(BIN)/pushcli push configs/trials/push-icetea.yaml -o $(FIG)/fig11a-icetea.mcap
	$(BIN)/pushcli push configs/trials/push-icetea.yaml --set object=configs/objects/coffee.yaml -o $(FIG)/fig11b-coffee.mcap
	$(BIN)/pushcli push configs/trials/push-icetea.yaml --set object=configs/objects/cereal.yaml -o $(FIG)/fig11c-cereal.mcap
	$(BIN)/pushcli push configs/trials/push-icetea.yaml --set $(POKE) -o $(FIG)/fig11d-icetea-poke.mcap
	@for run in fig11a-icetea fig11b-coffee fig11c-cereal fig11d-icetea-poke; do \
	  $(BIN)/pushcli plot $(FIG)/$$run.mcap -o figures/$$run.png || exit $$?; \
	done
	$(BIN)/pushcli sweep configs/sweeps/push-objects.yaml -o $(SWEEPS)/push-objects --resume
	$(BIN)/pushcli report $(SWEEPS)/push-objects --by object -o figures/fig11-objects.png
	@echo
	@echo "figures/: fig4 (a straight push), fig6a/6c (prediction at 1 and 15 Hz), fig6-camera-rate (error"
	@echo "against the camera's rate), fig11a-d (pushes of the three boxes, one poked), fig11-objects (success"
	@echo "and error per box, with and without a poke)."

clean:  ## Remove the virtualenv, caches and run outputs
	rm -rf $(VENV) .venv-pusht .venv-latest .venv-lock .pytest_cache .mypy_cache .ruff_cache .hypothesis build dist *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
	find logs -mindepth 1 ! -name .gitkeep -delete 2>/dev/null || true
