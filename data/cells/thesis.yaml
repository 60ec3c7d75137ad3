# The thesis's cell (Bo, "An Autonomous Procedure for Scoop-Grasp Exploiting Hand
# Reconfigurability", section 3.3 and appendix A): what several plugins must agree on.
# A deployment names this file under `cell:`; every component that declares one of these
# quantities as a cell parameter takes its value from here, and `ssg validate` refuses a
# component that sets it otherwise (docs/deployments.md, "The cell").

# The table: its top 2 cm below the robot base (section 3.3.1), level.
table_height_m: -0.02
table_normal: [0, 0, 1]

# The robot model (arm, F/T sensor, hand): empty = the installed iiwa7_ssg.urdf.
urdf_file: ""

# The Kinect v2 depth camera: intrinsics of the 512 x 424 depth image, and its pose in the
# robot base frame from the thesis's calibration (x, y, z [m], qx, qy, qz, qw).
width: 512
height: 424
fx: 365.5
fy: 365.5
cx: 254.9
cy: 205.4
x_base_camera: [1.420784375934, -0.19161267310600003, 0.660886756056, 0.6950702398320793,
                0.48368126750385504, -0.33229705522837943, -0.41534137796779547]
