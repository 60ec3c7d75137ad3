# The MuJoCo cell on simulated time (docs/sim.md): the simulator (arm holding q_home,
# Soft ScoopGripper in C1, three objects of data/scenes/three_objects.yaml on the
# table) renders depth frames of its physics scene at the thesis camera pose; the
# tabletop segmenter boxes the objects (removing the arm with the simulator's joint
# states) and the logger prints them. One process on `clock: sim`: its own executor
# acknowledges every step, which is what drives the simulator in lock-step.
# Paths are relative to the repository root.
name: sim_world
domain: 0
cell: ../data/cells/thesis.yaml   # table, robot model, camera: shared by the plugins
network:
  interfaces: [lo]
processes:
  - name: cell
    clock: sim
    run_for_s: 20           # [s] of simulated time: a bound, the logger ends the run first
    components:
      - name: segmenter
        plugin: ssg.segmenter.tabletop
        parameters:
          # Nothing in this scene is higher than 0.16 m (red_box); the fingers at q_home
          # hang 0.37 m above the table, and the self-filter removes them (docs/perception.md).
          max_height_m: 0.25
      - name: logger
        plugin: ssg.util.object_logger
        parameters:
          expect_frames: 5  # frames at 0.001, 0.2, 0.4, 0.6, 0.8 s of simulated time
          print_every: 1
          timeout_s: 10
      - name: world
        plugin: ssg.sim.mujoco
        parameters:
          objects_file: data/objects/thesis.yaml
          scene_file: data/scenes/three_objects.yaml
          mode: lockstep
          camera_rate_hz: 5
          seed: 7
