# Thin wrapper: the two README commands. Everything real lives in scripts/ and CMake.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: run demo test build deps configure bench clean

deps:
	@bash scripts/setup-deps.sh

configure: deps
	@bash scripts/configure.sh $(BUILD_DIR)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The main job: one scoop-grasp trial in simulation (deployments/sim.yaml through
# `ssg grasp`): every stage's progress, then the result and the time of each stage.
run: build
	@$(BUILD_DIR)/bin/ssg grasp --objects data/objects/thesis.yaml --object cbox \
	  --x 0.6 --y 0.0 --yaw 0.6

# The perception demo of the first issues: simulated Kinect -> segmenter -> logger.
demo: build
	@$(BUILD_DIR)/bin/ssg run deployments/perception_demo.yaml

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300

# Every benchmark, each with the command of its README: pub/sub vs raw Cyclone
# (bench/run.sh), then hand, perception (medians of 5), arm (its own pose statistics) and
# the simulator's depth camera (medians of 5, one core).
bench: build
	@bash bench/run.sh $(BUILD_DIR)
	@echo "== ssg_hand_bench" && $(BUILD_DIR)/bin/ssg_hand_bench --benchmark_min_time=0.2
	@echo "== ssg_perception_bench" && $(BUILD_DIR)/bin/ssg_perception_bench \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@echo "== ssg_arm_planning_bench" && $(BUILD_DIR)/bin/ssg_arm_planning_bench
	@echo "== ssg_sim_bench" && taskset -c 0 $(BUILD_DIR)/bin/ssg_sim_bench \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf $(BUILD_DIR)
