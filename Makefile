# Two commands on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip

.PHONY: venv demo test test-fast lint bench bench-fast bench-planning expert-tables shield-tables comparison results scale scale-add reproduce-scale worlds worlds-add seeds seeds-fast clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	# Prefer the CPU build of torch that this machine keeps on disk; fall back to the registry.
	$(PIP) install -q "torch==2.13.0" 2>/dev/null || $(PIP) install -q "torch>=2.4"
	$(PIP) install -q -e ".[dev]"
	touch $@

venv: $(VENV)/.installed

demo: venv
	$(VENV)/bin/mrtanav demo

# the extras the suite tests (adapters: SB3, TorchRL, BenchMARL; videos: imageio)
TEST_EXTRAS := dev,sb3,torchrl,benchmarl,video,deploy,ray
# the torch already installed is pinned: an extra must never pull another (CUDA) build of it
$(VENV)/.test-extras: $(VENV)/.installed pyproject.toml
	$(PY) -c "import torch; print('torch==' + torch.__version__.split('+')[0])" > $(VENV)/torch-constraint.txt
	$(PIP) install -q -e ".[$(TEST_EXTRAS)]" -c $(VENV)/torch-constraint.txt
	touch $@

# one thread per process (docs/threads.md) in two pytest-xdist workers, one per core (docs/testing.md);
# the 25 slowest tests are listed at the end
TEST_ENV := OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 MRTANAV_THREADS=1
XDIST := -n 2 --dist worksteal
test: venv $(VENV)/.test-extras
	$(TEST_ENV) $(PY) -m pytest $(XDIST) --durations=25

# the edit loop: every test not marked slow (under a minute)
test-fast: venv $(VENV)/.test-extras
	$(TEST_ENV) $(PY) -m pytest $(XDIST) -m "not slow"

lint: venv
	$(VENV)/bin/ruff check mrtanav tests benchmarks tools examples ros2

# every benchmark -> benchmarks/results-*.json -> the tables in benchmarks/README.md
BENCH := $(PY) benchmarks
bench: venv
	$(PIP) install -q -e ".[dev,bench]"
	$(BENCH)/eval_speed.py --out benchmarks/results-eval_speed.json > /dev/null
	$(BENCH)/decision_latency.py --out benchmarks/results-decision_latency.json > /dev/null
	$(BENCH)/sim_throughput.py --out benchmarks/results-sim_throughput.json > /dev/null
	$(BENCH)/scale_throughput.py --out benchmarks/results-scale_throughput.json > /dev/null
	$(BENCH)/vmas_compare.py --out benchmarks/results-vmas_compare.json > /dev/null
	$(BENCH)/train_throughput.py --out benchmarks/results-train_throughput.json > /dev/null
	$(BENCH)/ppo_profile.py --out benchmarks/results-ppo_profile.json > /dev/null
	$(BENCH)/threads.py --out benchmarks/results-threads.json > /dev/null
	$(BENCH)/tables.py --write

# issue 35's fast any-N learner: old and new recipes interleaved in one run, batch-1 latency, the design table
# (from the runs in runs/fast2/, docs/results/fast/legs.md), then the tables in benchmarks/README.md
FAST_RUNS_DIR ?= runs/fast2
FAST_DESIGNS := n2-s0 n2-s1 n2-s2 n2-s3 n2-s4 wide-s0 tiny-s0 novnorm-s0 ep4-s0
bench-fast: venv
	$(PIP) install -q -e ".[dev,deploy]"
	$(BENCH)/train_throughput.py --interleave --configs fast any-n fast-any-n fast-any-n-mix --no-reference \
		--out benchmarks/results-train_fast.json > /dev/null
	$(BENCH)/fast_latency.py --rounds 21 --out benchmarks/results-fast_latency.json > /dev/null
	$(BENCH)/fast_designs.py $(addprefix $(FAST_RUNS_DIR)/,$(FAST_DESIGNS)) --out benchmarks/results-fast_designs.json > /dev/null
	$(BENCH)/tables.py --write

# issues 33, 34 and 36: the expert's real-time factor and planning time, the shield's check per robot, the student's
# decision against team size, then the tables
bench-planning: venv
	$(BENCH)/expert_speed.py --out benchmarks/results-expert_speed.json > /dev/null
	$(BENCH)/shield_speed.py --out benchmarks/results-shield_speed.json > /dev/null
	$(BENCH)/decision_scale.py --out benchmarks/results-decision_scale.json > /dev/null
	$(BENCH)/tables.py --write

# every method on paper-test, 2 simulated h x 3 seeds (about 15 min on 2 cores)
METHODS := pretrained long long-hungarian long-minmax fan fan-hungarian fan-minmax hungarian-orca minmax-orca greedy-orca
# A fresh folder (runs/comparison-<time>) unless REFRESH=1, which rewrites the shipped docs/results/comparison.
STAMP := $(shell date -u +%Y%m%d-%H%M%S)
COMPARISON_OUT := $(if $(REFRESH),docs/results/comparison,runs/comparison-$(STAMP))
RANDOM_GOALS_METHODS := pretrained long long-hungarian fan fan-hungarian hungarian-orca minmax-orca
comparison: venv
	$(VENV)/bin/mrtanav compare --methods $(METHODS) --scenario paper-test --sim-hours 2 --seeds 0 1 2 \
		--out $(COMPARISON_OUT) $(if $(REFRESH),--overwrite,)
	$(VENV)/bin/mrtanav compare --methods $(RANDOM_GOALS_METHODS) --scenario paper-random-goals --sim-hours 2 \
		--seeds 0 1 2 --out $(COMPARISON_OUT)/random-goals --overwrite
	$(if $(REFRESH),$(PY) tools/results_tables.py --write,)

# the shipped policy on every setting of its model card (test seeds, 2 h each: docs/results/eval-*, about 7 min),
# then every generated table of the README and the model cards
results: venv
	$(PY) tools/eval_shipped.py
	$(PY) tools/results_tables.py --write
	$(PY) tools/any_n_card.py --write
	$(PY) tools/any_n_v1_card.py --write

# docs/results/scale: every method on the any-N rows (paper-test, scale-N, dense-N), 2 simulated h x 3 seeds per
# method and scenario (hours on 2 cores: scale-32 episodes last up to 480 s). The paper network runs at N = 2 only.
# expert: the privileged planner (docs/baselines.md); +shield: the same policy behind the action shield (docs/shield.md)
SCALE_METHODS := any-n any-n+shield any-n-v1 any-n-v1+shield expert pretrained hungarian-orca minmax-orca greedy-orca long-hungarian fan-hungarian
SCALE_ROWS := paper-test,scale-4,scale-8,dense-4,dense-8,scale-16,scale-32
# RESUME=1 (with REFRESH=1 or SCALE_OUT=...) continues a stopped run: finished scenarios are kept
SCALE_OUT := $(if $(REFRESH),docs/results/scale,runs/scale-$(STAMP))
# JOBS: evaluations in that many processes at one thread each (the numbers do not depend on it)
JOBS ?= 2
scale: venv
	$(VENV)/bin/mrtanav compare --methods $(SCALE_METHODS) --scenario $(SCALE_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out $(SCALE_OUT) --jobs $(JOBS) $(if $(RESUME),--resume,$(if $(REFRESH),--overwrite,))

# METHODS added to the committed tables without evaluating the other methods again (compare --add: each row's
# other methods are kept from its summary.json), e.g. make scale-add METHODS="any-n any-n+shield"; RESUME=1 continues
scale-add: venv
	$(VENV)/bin/mrtanav compare --methods $(METHODS) --scenario $(SCALE_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out docs/results/scale --jobs $(JOBS) --add $(if $(RESUME),--resume,)

worlds-add: venv
	$(VENV)/bin/mrtanav compare --methods $(METHODS) --scenario $(WORLD_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out docs/results/worlds --jobs $(JOBS) --add $(if $(RESUME),--resume,)
	$(PY) tools/worlds_card.py --write

# a plain `mrtanav eval` of any-n-v1 on scale-16, seed 0, against the card's pooled row (about 5 min; kept in
# docs/results/scale/reproduce-scale-16-seed0.json, which the any-n-v1 model card quotes)
reproduce-scale: venv
	$(PY) tools/reproduce_row.py --policy any-n-v1 --scenario scale-16 --seed 0 --write
	$(PY) tools/any_n_v1_card.py --write

# docs/results/worlds: every method on every complex world, plain and -realistic, 2 simulated h x 3 seeds (many hours
# on 2 cores; RESUME=1 keeps the finished worlds), then the sensitivity figure (latency, lidar noise) on clutter-4
WORLD_METHODS := any-n-worlds any-n-worlds+shield any-n any-n+shield any-n-v1 expert pretrained hungarian-orca long-hungarian fan-hungarian
WORLDS := clutter-2 clutter-4 clutter-8 movers-2 movers-4 movers-8 warehouse-2 warehouse-4 warehouse-8 stage2 dynamic
empty :=
space := $(empty) $(empty)
comma := ,
WORLD_ROWS := $(subst $(space),$(comma),$(strip $(foreach w,$(WORLDS),$(w) $(w)-realistic)))
WORLDS_OUT := $(if $(REFRESH),docs/results/worlds,runs/worlds-$(STAMP))
worlds: venv
	$(VENV)/bin/mrtanav compare --methods $(WORLD_METHODS) --scenario $(WORLD_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out $(WORLDS_OUT) --jobs $(JOBS) $(if $(RESUME),--resume,$(if $(REFRESH),--overwrite,))
	$(PY) tools/sensitivity.py --world clutter-4 --policies any-n-worlds any-n-v1 hungarian-orca --sim-hours 0.5 --seeds 0 --jobs $(JOBS) \
		--out $(WORLDS_OUT)
	$(if $(REFRESH),$(PY) tools/worlds_card.py --write,)

# docs/results/expert: issue 33's protocol for the privileged planner, expert beside hungarian-orca (the makespan
# reference) and fan-hungarian on the any-N rows and every complex world (2 simulated h x test seeds 0-2; hours on 2
# cores: RESUME=1 keeps every finished evaluation), then the targets block of docs/results/expert/README.md
EXPERT_METHODS := expert hungarian-orca fan-hungarian
EXPERT_OUT ?= docs/results/expert
expert-tables: venv
	$(VENV)/bin/mrtanav compare --methods $(EXPERT_METHODS) --scenario $(SCALE_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out $(EXPERT_OUT)/scale --jobs $(JOBS) $(if $(RESUME),--resume,--overwrite)
	$(VENV)/bin/mrtanav compare --methods $(EXPERT_METHODS) --scenario $(WORLD_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out $(EXPERT_OUT)/worlds --jobs $(JOBS) $(if $(RESUME),--resume,--overwrite)
	$(PY) tools/expert_card.py --write

# issue 34's protocol for the action shield: each policy of SHIELD_SCALE / SHIELD_WORLDS behind the shield, added to
# the protocol tables docs/results/scale and docs/results/worlds beside its unshielded row (compare --add: nothing
# else is evaluated again; 2 simulated h x test seeds 0-2; hours on 2 cores: RESUME=1 keeps every finished
# evaluation), then the targets block of docs/results/shield/README.md and the cards that read those tables
SHIELD_SCALE := any-n-v1+shield fan-hungarian+shield
SHIELD_WORLDS := any-n-worlds+shield fan-hungarian+shield
shield-tables: venv
	$(VENV)/bin/mrtanav compare --methods $(SHIELD_SCALE) --scenario $(SCALE_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out docs/results/scale --jobs $(JOBS) --add $(if $(RESUME),--resume,)
	$(VENV)/bin/mrtanav compare --methods $(SHIELD_WORLDS) --scenario $(WORLD_ROWS) --sim-hours 2 --seeds 0 1 2 \
		--out docs/results/worlds --jobs $(JOBS) --add $(if $(RESUME),--resume,)
	$(PY) tools/shield_card.py --write
	$(PY) tools/any_n_v1_card.py --write
	$(PY) tools/worlds_card.py --write

# the pretrained recipe from scratch with 5 training seeds on a local Ray instance (hours on 2 cores; resumable with
# RESUME=1), then its across-seed report into docs/results/seeds (docs/sweeps.md); REPORT_ONLY=1 re-renders the report;
# SEEDS="2 3 4" runs only those seeds, CARRY=docs/results/seeds/report.json keeps an earlier report's finished seeds
SEEDS_OUT ?= runs/seeds-pretrained
seeds: venv $(VENV)/.test-extras
	$(if $(REPORT_ONLY),,$(VENV)/bin/mrtanav sweep sweeps/pretrained-seeds.yaml --out $(SEEDS_OUT) \
		$(if $(SEEDS),--seeds $(SEEDS),) $(if $(RESUME),--resume,))
	$(VENV)/bin/mrtanav sweep-report $(SEEDS_OUT) --out docs/results/seeds $(if $(CARRY),--carry $(CARRY),)

# the fast any-N network's N = 2 recipe (issue 35) with 5 training seeds, 600k robot-steps each (about 15 min on
# 2 cores, one trial at a time on one thread), then its across-seed report into docs/results/seeds-fast;
# RESUME=1 and REPORT_ONLY=1 as for `seeds`
FAST_SEEDS_OUT ?= runs/seeds-fast
seeds-fast: venv $(VENV)/.test-extras
	$(if $(REPORT_ONLY),,$(VENV)/bin/mrtanav sweep sweeps/fast-seeds.yaml --out $(FAST_SEEDS_OUT) $(if $(RESUME),--resume,))
	$(VENV)/bin/mrtanav sweep-report $(FAST_SEEDS_OUT) --out docs/results/seeds-fast

clean:
	rm -rf $(VENV) *.egg-info .pytest_cache
