# One-command set-up and runs for visual_collision_learning (Debian 12's ROS 1 in /usr, or Ubuntu 20.04
# with /opt/ros/noetic). Every target installs what is missing first.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
.DEFAULT_GOAL := demo

WS       := $(CURDIR)/catkin_ws
PKG      := visual_collision_learning
RESULTS  ?= $(CURDIR)/results/latest
# The same learning under camera noise (issue: a real camera is never noise-free): body tracking and Jacobian.
NOISE    ?= 3
RESULTS_NOISE ?= $(CURDIR)/results/latest_noise$(NOISE)
JOBS     ?= 2
# make demo records the main run to results/latest/experiment.bag (~0.8 MB a frame, ~2 GB) for replay.launch and
# offline.launch; RECORD=false skips it.
RECORD   ?= true
ROS_PORT ?= 11411
# make soak: its own master port, the commands it drives and where soak.json goes.
SOAK_PORT ?= 11611
COMMANDS ?= 3000
SOAK_RESULTS ?= $(CURDIR)/results/soak
# catkin needs /usr/bin/python3 (with catkin_pkg) even when another python3 comes first on PATH.
ROS_ENV  := export PATH=/usr/bin:$$PATH; \
            if [ -f /opt/ros/noetic/setup.bash ]; then source /opt/ros/noetic/setup.bash; fi;
DEVEL    := $(ROS_ENV) source $(WS)/devel/setup.bash;
CMAKE_ARGS := -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON \
              $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

.PHONY: deps build demo sim-demo eval test sanitize bench soak lint clean

deps:
	@bash tools/install_deps.sh

build: deps
	@$(ROS_ENV) cd $(WS) && catkin_make $(CMAKE_ARGS) -j$(JOBS) | grep -v -E '^(\[ *[0-9]+%\] (Built target|Generating)|make\[[0-9]\]: )' || \
	  { echo "build failed"; exit 1; }

# The whole experiment, headless, default scene: results/latest/{metrics.json,report.md,figures/,models/,experiment.bag}.
# First body acquisition and the Jacobian at camera noise sigma = $(NOISE) (results/latest_noise$(NOISE)/), then
# every phase without noise; report.md shows the noisy run's tracking and Jacobian figures beside its own.
DEMO_LOG := grep --line-buffered -E '\[(body_acquisition|jacobian_learning|jacobian_estimator|body_tracker|collision_learning|evaluator)\]|(reaching|avoidance) [0-9]+/|planner grid|phase [0-9]|ready|learning (on|off)|FATAL|ERROR|WARN|wrote' || true
demo: build
	@rm -f $(RESULTS)/metrics.json $(RESULTS)/report.md $(RESULTS)/experiment.bag $(RESULTS_NOISE)/metrics.json $(RESULTS_NOISE)/report.md
	@mkdir -p $(RESULTS) $(RESULTS_NOISE)
	@echo "== run 1 of 2: body acquisition and Jacobian at camera noise sigma = $(NOISE) -> $(RESULTS_NOISE)"
	@$(DEVEL) export ROS_MASTER_URI=http://localhost:$(ROS_PORT); \
	  roslaunch -p $(ROS_PORT) $(PKG) experiment.launch results_dir:=$(RESULTS_NOISE) noise:=$(NOISE) \
	    phases:=body_acquisition,jacobian_learning 2>&1 | $(DEMO_LOG)
	@test -s $(RESULTS_NOISE)/metrics.json || { echo "demo: the noisy run wrote no metrics to $(RESULTS_NOISE): see the log above"; exit 1; }
	@echo "== run 2 of 2: every phase, the scene's own camera noise -> $(RESULTS)"
	@$(DEVEL) export ROS_MASTER_URI=http://localhost:$(ROS_PORT); \
	  roslaunch -p $(ROS_PORT) $(PKG) experiment.launch results_dir:=$(RESULTS) compare:=$(RESULTS_NOISE) record:=$(RECORD) 2>&1 | $(DEMO_LOG)
	@test -s $(RESULTS)/report.md || { echo "demo: no report written to $(RESULTS): see the log above"; exit 1; }
	@if [ "$(RECORD)" = true ]; then test -s $(RESULTS)/experiment.bag || { echo "demo: no experiment.bag in $(RESULTS)"; exit 1; }; fi
	@echo; cat $(RESULTS)/report.md

# The whole experiment, one parameter set (config/experiment.yaml), on every scene and seed given (default: every
# config/scenes/*.yaml, seed 1), EVAL_JOBS runs at once on masters of their own (0: one per two cores):
# $(EVAL_RESULTS)/summary.{md,json}, a row per scene and seed beside the paper and the targets. Fails when a run
# fails; a missed target is in the table, not a failure. make eval SCENES=a.yaml,b.yaml SEEDS=1,2,3
SCENES   ?=
SEEDS    ?= 1
EVAL_JOBS ?= 0
EVAL_PORT ?= 11711
EVAL_RESULTS ?= $(CURDIR)/results/eval
eval: build
	@$(DEVEL) rosrun $(PKG) eval.py --results $(EVAL_RESULTS) --seeds $(SEEDS) --jobs $(EVAL_JOBS) \
	  --port $(EVAL_PORT) $(if $(SCENES),--scenes $(SCENES))

# The simulator alone through a scripted sweep (stereo images, a blocked command): results/sim/.
sim-demo: build
	@mkdir -p $(CURDIR)/results/sim
	@$(DEVEL) export ROS_MASTER_URI=http://localhost:$(ROS_PORT); \
	  roslaunch -p $(ROS_PORT) --screen $(PKG) sim_demo.launch results_dir:=$(CURDIR)/results/sim
	@test -s $(CURDIR)/results/sim/summary.json || { echo "sim-demo: no summary written"; exit 1; }
	@cat $(CURDIR)/results/sim/summary.md

test: build
	@rm -rf $(WS)/build/test_results
	@# --force-cmake with the devel space sourced: on a fresh clone the first configure cached an empty
	@# PYTHONPATH for the test runner, and the Python tests could not import the package's messages.
	@$(DEVEL) cd $(WS) && catkin_make --force-cmake $(CMAKE_ARGS) -j$(JOBS) tests > $(WS)/build/tests_build.log 2>&1 || \
	  { tail -50 $(WS)/build/tests_build.log; echo "0 passed, 1 failed"; exit 1; }
	@$(DEVEL) cd $(WS) && catkin_make $(CMAKE_ARGS) -j1 run_tests 2>&1 | tee $(WS)/build/run_tests.log | \
	  grep -E '^\[ *(RUN|OK|FAILED|PASSED) |^\[ROSTEST\]|^(SUMMARY|RESULT|FAILURE|ERROR)|^ \* ' || true
	@lint_rc=0; $(ROS_ENV) cd $(WS)/src && catkin_lint -W2 --strict $(PKG) || lint_rc=$$?; \
	  /usr/bin/python3 $(CURDIR)/tools/count_test_results.py $(WS)/build/test_results --check catkin_lint=$$lint_rc

# The gtests and rostests built with AddressSanitizer and UndefinedBehaviorSanitizer in catkin_ws/build_sanitize and
# devel_sanitize (not part of make test: a sanitized build and run take long). Fails on any failed test or report.
sanitize: deps
	@JOBS=$(JOBS) bash tools/sanitize.sh

# The benchmarks are built with the workspace; run each one.
bench: build
	@for b in $(WS)/devel/lib/$(PKG)/*_bench; do echo "== $$(basename $$b)"; $$b --benchmark_counters_tabular=true; done

# A soak (not a timed test): the simulator and the learners in one manager through $(COMMANDS) commands; fails if
# one is lost or the manager's resident memory grows 5 % or more: $(SOAK_RESULTS)/soak.json.
soak: build
	@rm -f $(SOAK_RESULTS)/soak.json
	@mkdir -p $(SOAK_RESULTS)
	@$(DEVEL) export ROS_MASTER_URI=http://localhost:$(SOAK_PORT); \
	  roslaunch -p $(SOAK_PORT) $(PKG) soak.launch results_dir:=$(SOAK_RESULTS) commands:=$(COMMANDS) 2>&1 | \
	  grep --line-buffered -E '\[soak\]|\[body_tracker\]|\[jacobian_estimator\]|learning (on|off)|FATAL|ERROR|died' || true
	@$(DEVEL) rosrun $(PKG) soak.py --check $(SOAK_RESULTS)/soak.json

lint: deps
	@$(ROS_ENV) cd $(WS)/src && catkin_lint -W2 $(PKG)

clean:
	rm -rf $(WS)/build $(WS)/devel $(WS)/build_sanitize $(WS)/devel_sanitize
