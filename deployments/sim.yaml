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
          # A bevelled knife-edge scoop with its own friction, the change that gets it
          # under boxes (docs/sim.md, "Getting under boxes").
          scoop_bevel_length_m: 0.02
          scoop_friction: 0.3
          # Fingers with more friction than the table (an estimate for the TPU modules on
          # cardboard): closing on a flat top they drag the object onto the plate instead
          # of sliding over it (docs/sim.md, "Fingers that drag"). 1.0 with the controller's
          # hold_height_after_contact (the lying box 10/10; 7/10 without the hold); 1.2
          # knocked the upright water bottle over more often (5/10 against 10/10).
          # 1 mm of play in the finger tendon: the open C2 fingers bend back along a bottle
          # wider than their opening (docs/arm.md, "Objects wider than the open fingers").
          finger_friction: 1.0
          finger_tendon_slack_m: 0.001
      - name: segmenter
        plugin: ssg.segmenter.tabletop
      - name: selector
        plugin: ssg.selector.thesis
      - name: planner
        plugin: ssg.planner.ompl
        # Half the joint speed limits to the pre-grasp (the hand at most ~0.65 m/s); the
        # carry of the grasped object at most 10 cm/s at the hand, as in the thesis's
        # trials (chapter 4), `carry_hand_speed_mps` (default 0.10). OMPL's full path
        # simplification: the C1 approach 7.2 -> 4.9 rad, C3 6.3 -> 2.6 rad of joint path
        # for 50-140 ms of planning (the cube and the red box at 0.7, 0, 0.3).
        # A second pre-grasp 0.16 m back when the open fingers collide with the target at
        # every one at 0.1 m (the C2 bottles, docs/arm.md).
        parameters: {velocity_scale: 0.5, simplify: ompl_default, clear_fingers_standoff_m: 0.16}
        remap: {configuration: plan_request, trajectory: planned_trajectory, status: planner_status}
      - name: controller
        plugin: ssg.controller.hybrid_force_velocity
        # No tilt of eq. 3.3.9 while sliding: the hand model's C1 closure signature
        # (29 deg, Table 3.3 says 15) asks for alpha = 0.92 rad, and tilting that far
        # about the scoop hinge drives the palm into the table (26.8 N, force-limit abort,
        # measured). docs/sim.md, "End to end".
        # Object contact at a 0.15 N rise of the force against the slide (default 0.6): a
        # pushed object resists with its sliding friction, 0.31 N for the 63 g box at
        # mu 0.5 (red_box 0.30 N, the apple 0.35 N), which the default never saw (the box
        # was pushed 24 cm, object_not_found); the baseline-tracked friction of the free
        # slide varies far less than 0.15 N, and the 300 g cube is still met after 31 mm.
        # Force limit 60 N: when the fingers close on an object on the plate they squeeze
        # it against the table through the plate, a transient the force loop relieves in
        # ~0.1 s by raising the hand: 23 N on the cube, 34-41 N on the lying water bottle
        # (which aborted at 40 N, then succeeded with the limit out of the way). It is the
        # grip, not a collision; collisions on the way home were seen at 59 N and more.
        # A 2 cm overrun past the detected face counts as the object met too: the 12 g
        # candy tube pushes back with 0.05 N, under object_force_n (counted from the grasp
        # goal's object distance, the task's). A force rise counts only within 2 cm of the
        # detected face: the open C2 fingers sliding along a bottle's sides read 0.15 N
        # 6 cm early and closed on nothing (docs/arm.md, "Objects wider than the open
        # fingers"). The hand keeps its height after the contact: the C1 fingers pressing
        # on the lying box's top (1.2-4 N) would lift it and droop the plate against the
        # box (docs/sim.md, "Fingers that drag").
        parameters: {tilt_gain: 0, force_limit_n: 60, object_force_n: 0.15,
                     vision_contact_overrun_m: 0.02, hold_height_after_contact: true,
                     object_force_window_m: 0.02}
        remap: {trajectory: arm_trajectory, command: controller_command, close_gripper: gripper_command}
      - name: gripper
        plugin: ssg.gripper.ssg
        # Thresholds of Fig. 3.20 scaled to the simulated hand, whose fingers bend with far
        # less tendon force than the TPU modules (0.16 N*m on a cube where the real hand
        # reads above 1.4 N*m; docs/sim.md): contact at 0.5 N*m, closing at 0.8, up to 1.0.
        # The scoop winds with 0.1 N*m when the fingers close from the sides (C2, C3): at
        # 2.5 the plate swings to its hinge limit and tips a tall box held by the fingers
        # off it (C3 scoop rate 0); at 0.1 it rises to the object's bottom and stays
        # pressed on it. Under fingers closing from above (C1) it clamps with 1.0: at 0.1
        # the cube and the apple were lost in the carry; at 2.5 (250 N of rope) the plate
        # levers the dragged lying box, its far half on the table, into the wrist: 61-106 N,
        # force-limit aborts (docs/sim.md, "Fingers that drag").
        parameters: {backend: topics, finger_closed_rad: 6.0, contact_torque_nm: 0.5,
                     flexing_torque_limit_nm: 0.8, max_torque_nm: 1.0, torque_ramp_nm_per_s: 1.0,
                     scoop_torque_limit_nm: 0.1, scoop_clamp_torque_nm: 1.0}
        remap: {command: gripper_command, status: gripper_status}
      - name: task
        plugin: ssg.task.scoop_grasp
        # Held-object finger load 0.1 N*m: with the fingers 15 mm higher in C1 (the
        # dovetail offset, docs/hand.md) a held 300 g cube read 0.15 N*m at the final pose;
        # the camera's checks (not left at its place, one object fewer on the table) are
        # what tells a held object from a lost one in the simulation.
        parameters: {exit_when_done: true, capture_period_s: 0.25, held_torque_nm: 0.1}
