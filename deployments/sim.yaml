# The whole scoop-grasp pipeline on the simulator, in one process, lock-step: the
# simulated time drives every component, so a run does not depend on the host's
# speed (docs/sim.md). `make run` runs it through `ssg grasp` (which swaps the scene and
# adds a ground-truth evaluator); `ssg run deployments/sim.yaml` runs it as it is.
# Paths are relative to the repository root.
name: sim
domain: 0
network:
  interfaces: [lo]
processes:
  - name: sim
    clock: sim              # lock-step with the simulator
    run_for_s: 300          # [s] of simulated time: a trial that hangs still ends
    components:
      - name: world
        plugin: ssg.sim.mujoco
        parameters:
          objects_file: data/objects/thesis.yaml
          scene_file: data/scenes/one_object.yaml
          mode: lockstep
          control_rate_hz: 1000
          camera_rate_hz: 0   # frames only on request: the task asks while it looks
          seed: 1
      - name: segmenter
        plugin: ssg.segmenter.tabletop
      - name: selector
        plugin: ssg.selector.thesis
      - name: planner
        plugin: ssg.planner.ompl
        remap: {configuration: plan_request, trajectory: planned_trajectory, status: planner_status}
      - name: controller
        plugin: ssg.controller.hybrid_force_velocity
        # No tilt of eq. 3.3.9 while sliding: the hand model's C1 closure signature
        # (29 deg, Table 3.3 says 15) asks for alpha = 0.92 rad, and tilting that far
        # about the scoop hinge drives the palm into the table (26.8 N, force-limit abort,
        # measured). docs/sim.md, "End to end".
        parameters: {tilt_gain: 0, force_limit_n: 40}
        remap: {trajectory: arm_trajectory, command: controller_command, close_gripper: gripper_command}
      - name: gripper
        plugin: ssg.gripper.ssg
        parameters: {backend: topics, finger_closed_rad: 6.0}
        remap: {command: gripper_command, status: gripper_status}
      - name: task
        plugin: ssg.task.scoop_grasp
        parameters: {exit_when_done: true, capture_period_s: 0.25}
