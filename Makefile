# campaign: LIGGGHTS splash campaigns. `make demo` and `make test` install what is missing first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS    ?= $(shell nproc)
NICE    ?= nice -n 19

.PHONY: setup liggghts demo test test-fast coverage mutation inputs sweep bench validate reproduction clean slurm-up slurm-down docs converge faithful faithful-tables

setup: liggghts $(VENV)/.installed

liggghts:
	@command -v liggghts >/dev/null 2>&1 || { \
	  echo "installing LIGGGHTS from Debian (liggghts, without recommends)"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends liggghts; }

$(VENV)/.installed: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip "setuptools>=77"
	$(BIN)/pip install -q -e '.[test]'
	touch $@

demo: setup
	$(BIN)/campaign run sweeps/demo.yaml -j $(JOBS)
	$(BIN)/campaign report sweeps/demo.yaml

test: setup
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q -n $(JOBS) --dist loadgroup

test-fast: setup
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q -m "not liggghts"

coverage: setup
	mkdir -p runs/coverage
	$(BIN)/python -m pytest -q --cov=campaign --cov=analysis --cov-report=json:runs/coverage/coverage.json \
	  --cov-report=html:runs/coverage/html
	$(BIN)/python scripts/coverage_report.py runs/coverage/coverage.json > runs/coverage/table.txt; \
	  status=$$?; cat runs/coverage/table.txt; exit $$status

# mutants of the modules the numbers rest on ([tool.mutmut] in pyproject.toml) against the binary-free tests;
# a fresh copy each time (a stale copy of an unmutated module would judge mutants against old code).
# Writes runs/mutation/{score.json,survivors.txt,mutmut.log}; fails under 85% killed. Not part of `make test`.
mutation: setup
	rm -rf runs/mutation/mutants
	mkdir -p runs/mutation
	start=$$(date +%s); $(NICE) $(BIN)/mutmut run --max-children $(JOBS) > runs/mutation/mutmut.log 2>&1; \
	  status=$$?; end=$$(date +%s); \
	  if [ $$status != 0 ]; then tail -n 40 runs/mutation/mutmut.log; exit $$status; fi; \
	  $(BIN)/python scripts/mutation_report.py --runtime-s $$((end - start))

inputs: setup
	$(BIN)/python -m studies.reference_decks liggghts_inputs

sweep: setup
	$(BIN)/campaign run sweeps/dun2022.yaml -j $(JOBS)
	$(BIN)/campaign report sweeps/dun2022.yaml

validate: setup
	$(BIN)/python -m studies.capillary_validation --out docs/capillary_validation.md

# docs/reproduction.md (docs/figures/reproduction/, docs/guide/reproduction.md's scorecard_counts block) from the finished,
# reported workspaces runs/dun2022, runs/dun2022_disks and runs/bond_scan; reads tables only, never runs LIGGGHTS; a missing one gives a line.
reproduction: setup
	mkdir -p runs
	$(BIN)/python -m studies.reproduction --monolayer runs/dun2022 --disks runs/dun2022_disks \
	  --bond-scan runs/bond_scan --variant constant_ca=runs/bond_scan_constant_ca \
	  --variant inviscid=runs/bond_scan_inviscid --variant washino_paper=runs/bond_scan_washino_paper \
	  --out docs/reproduction.md --counts-out runs/scorecard_counts.md
	$(BIN)/python scripts/splice_block.py docs/guide/reproduction.md scorecard_counts runs/scorecard_counts.md

# the generated docs: the sweep reference and JSON schema (campaign schema, from campaign/spec.py), the
# README's blocks (scripts/readme_blocks.py: the shipped sweeps' plans, the exit codes), the splash
# definitions block of docs/guide/splash_definitions.md from the observables' registry
# (analysis/observables/), the faithful study's headline in docs/guide/speed_against_error.md, and
# docs/tables.md, the tables' data dictionary, from the columns.csv that `campaign report` writes for the
# smoke sweep (a few seconds of LIGGGHTS). tests/test_docs.py fails while any of them is stale.
DOCS_WS := runs/docs_smoke
SPLICE := $(BIN)/python scripts/splice_block.py
docs: setup
	mkdir -p runs
	$(BIN)/campaign schema --out docs/guide/sweep.schema.json
	$(BIN)/campaign schema --format markdown --out docs/guide/sweep_reference.md
	$(BIN)/python scripts/readme_blocks.py sweeps > runs/readme_sweeps.md
	$(SPLICE) README.md shipped_sweeps runs/readme_sweeps.md
	$(BIN)/python scripts/readme_blocks.py exit-codes > runs/readme_exit_codes.md
	$(SPLICE) README.md exit_codes runs/readme_exit_codes.md
	$(BIN)/python -m analysis.observables > runs/splash_definitions.md
	$(SPLICE) docs/guide/splash_definitions.md splash_definitions runs/splash_definitions.md
	$(SPLICE) docs/guide/speed_against_error.md convergence_faithful $(FAITHFUL_SUMMARY)
	$(BIN)/campaign run sweeps/smoke.yaml -j $(JOBS) --workspace $(DOCS_WS)
	$(BIN)/campaign report sweeps/smoke.yaml --workspace $(DOCS_WS) --tables-only
	$(BIN)/python -m analysis.datadict $(DOCS_WS)/tables/columns.csv > docs/tables.md

# BENCH_WS: the finished campaign whose records part 5 reads (critical path, idle core-seconds, beds' cost)
BENCH_WS ?= runs/dun2022
bench: setup
	$(BIN)/python -m benchmarks.run
	$(BIN)/python -m benchmarks.record --workspace $(BENCH_WS)
	$(BIN)/python -m benchmarks.scale

converge: setup
	$(BIN)/campaign converge sweeps/convergence.yaml -j $(JOBS)

# the faithful rung against the defaults, resumed across sessions and machines: the finished impacts of
# earlier ones are imported from FAITHFUL_RUNS (not run again), and every finished one is written back
# there, to be committed (campaign/archive.py), with the figures and table of the study (the table spliced
# between docs/guide/speed_against_error.md's convergence_faithful markers, scripts/splice_block.py). After a Ctrl-C
# (which ends the study before its tables), `make faithful-tables` builds and copies them.
FAITHFUL_RUNS := docs/results/convergence_faithful_runs.csv
FAITHFUL_SUMMARY := docs/results/convergence_faithful_summary.md
FAITHFUL_WS := runs/convergence_faithful
FAITHFUL_STUDY = $(BIN)/campaign converge sweeps/convergence_faithful.yaml --rungs 'faithful,dun2022' \
	  $(if $(wildcard $(FAITHFUL_RUNS)),--import $(FAITHFUL_RUNS))
FAITHFUL_COPY = mkdir -p $(dir $(FAITHFUL_RUNS)) docs/figures && \
	  cp $(FAITHFUL_WS)/tables/convergence_runs.csv $(FAITHFUL_RUNS) && \
	  cp $(FAITHFUL_WS)/tables/convergence_summary.md $(FAITHFUL_SUMMARY) && \
	  $(BIN)/python scripts/splice_block.py docs/guide/speed_against_error.md convergence_faithful $(FAITHFUL_SUMMARY) && \
	  for f in $(FAITHFUL_WS)/figures/convergence*.png; do \
	    cp "$$f" docs/figures/$$(basename "$$f" | sed 's/^convergence/convergence_faithful_dun2022/'); done
faithful: setup
	$(FAITHFUL_STUDY) -j $(JOBS); status=$$?; $(FAITHFUL_COPY); exit $$status

faithful-tables: setup
	$(FAITHFUL_STUDY) --no-run
	$(FAITHFUL_COPY)

slurm-up:
	bash scripts/slurm-cluster.sh up

slurm-down:
	bash scripts/slurm-cluster.sh down

clean:
	rm -rf runs
