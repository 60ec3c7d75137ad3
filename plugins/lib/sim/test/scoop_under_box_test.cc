// Getting the scoop under a box lying on the table (docs/sim.md, "Getting under boxes"):
// the scoop pressed on the table at 1 N slides 8 cm at 2 cm/s into the box, the fingers
// closing from 1 cm after the tip reached it (section 3.3.4: they close while the arm
// still slides), with the bevelled scoop and, as the control, with the square edge.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>

#include "sim_test_rig.h"
#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

using testing::ArmRig;
using testing::GraspPose;
using testing::SolveHand;

const Eigen::Vector3d kSite(0.70, -0.10, 0.0);
constexpr double kPitch = 0.04;
constexpr double kGap = 0.02;  // [m] from the scoop tip to the object's near face

struct Outcome {
  Eigen::Vector3d centre_H;      // the object's centre in {H}
  double bottom_above_table_m;  // the lowest corner of its box above the table
  bool touches_fingers = false;
};

// Slides into `object` lying on the table; close_fingers: at 1 cm past the near face;
// finger_friction: HandPhysics::finger_friction (0: the object's).
Outcome SlideInto(const std::string& object, bool bevel, bool close_fingers,
                  double finger_friction = 0.0) {
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  WorldSpec spec;
  spec.q_initial_rad = SolveHand(
      robot,
      GraspPose(kSite + Eigen::Vector3d(0, 0, spec.scene.table.top_z_m + 0.02), {1, 0, 0}, kPitch));
  if (bevel) {  // docs/sim.md, "Getting under boxes"
    spec.hand_physics.scoop_bevel_length_m = 0.020;
    spec.hand_physics.scoop_tip_thickness_m = 0.0;
    spec.hand_physics.scoop_friction = 0.3;
  }
  spec.hand_physics.finger_friction = finger_friction;
  spec.catalog = perception::ObjectCatalog::Load(SSG_SIM_TEST_CATALOG);
  const auto& o = spec.catalog.Get(object);
  perception::PlacedObject p;
  p.object = object;
  p.x_m = kSite.x() + spec.hand.scoop_length_m + kGap + o.size_m.x() / 2;
  p.y_m = kSite.y();
  spec.scene.objects = {p};
  World w(spec);
  ArmRig rig(&w);
  rig.Hold(0.3);
  rig.Tare();
  rig.Press(1.0, 3.0);
  const double x0 = w.X_base_hand().translation().x();
  bool closing = false;
  rig.MoveHand(
      {0.02, 0, 0}, 4.3, 0.3,
      [&] {
        if (close_fingers && !closing && w.X_base_hand().translation().x() - x0 > kGap + 0.01) {
          w.SetServoGoal(gripper::Motor::kFinger, 6.0, 1.0);
          closing = true;
        }
      },
      1.0);
  rig.Hold(0.5);
  const ObjectState s = w.Objects()[0];
  Outcome out;
  out.centre_H = w.X_base_hand().inverse() * s.X_base_object.translation();
  double lowest = INFINITY;
  const Eigen::Vector3d h = o.size_m / 2;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(),
                                 k & 4 ? h.z() : -h.z());
    lowest = std::min(lowest, (s.X_base_object * corner).z());
  }
  out.bottom_above_table_m = lowest - spec.scene.table.top_z_m;
  out.touches_fingers = s.touches_fingers;
  std::printf(
      "%-12s bevel %d fingers %d (friction %.2f): centre in {H} (%.4f, %.4f, %.4f) m, lowest box "
      "corner %.2f mm above the table\n",
      object.c_str(), bevel, close_fingers, finger_friction, out.centre_H.x(), out.centre_H.y(),
      out.centre_H.z(), 1e3 * out.bottom_above_table_m);
  return out;
}

// Tests that the bevelled scoop gets under the 65 mm, 300 g cube (cbox) with the fingers
// closing during the slide: the cube ends on the plate, off the table; with the square
// edge it is pushed ahead, as in the notes (0 of 30 boxes).
TEST(ScoopUnderBoxTest, BevelledScoopGetsUnderTheCube) {
  const hand::HandGeometry g;
  const Outcome bevelled = SlideInto("cbox", true, true);
  EXPECT_GT(bevelled.centre_H.y(), 0.0);
  EXPECT_LT(bevelled.centre_H.y(), g.scoop_length_m);
  EXPECT_GT(bevelled.bottom_above_table_m, 0.002);  // on the scoop, not on the table
  const Outcome square = SlideInto("cbox", false, true);
  EXPECT_GT(square.centre_H.y(), g.scoop_length_m + 0.02);  // pushed ahead of the tip
  EXPECT_LT(square.bottom_above_table_m, 0.001);             // still on the table
}

// Tests that fingers with more friction than the table drag the lying 140 x 180 x 51 mm,
// 63 g box towards the palm, its near half onto the plate (docs/sim.md, "Fingers that
// drag": centre from {H} y 135 to 72 mm), where with the object's friction (0.5, the
// table's) they slide over its top and it is pushed ahead of the tip.
TEST(ScoopUnderBoxTest, FingersWithFrictionDragTheBoxOntoThePlate) {
  const hand::HandGeometry g;
  const Outcome dragged = SlideInto("box", true, true, 1.2);
  EXPECT_LT(dragged.centre_H.y(), 0.09);
  EXPECT_TRUE(dragged.touches_fingers);
  const Outcome slid_over = SlideInto("box", true, true, 0.0);
  EXPECT_GT(slid_over.centre_H.y(), g.scoop_length_m + 0.05);  // near edge on the bevel at most
  EXPECT_FALSE(slid_over.touches_fingers);
}

// Reports the thesis's other low objects and the slide without the fingers (no assertion:
// docs/sim.md records the numbers).
TEST(ScoopUnderBoxTest, OtherObjectsAndWithoutFingers) {
  SlideInto("cbox", true, false);
  SlideInto("box", true, true);
  SlideInto("box", false, true);
  SlideInto("water_bottle", true, true);
  SlideInto("water_bottle", false, true);
}

}  // namespace
}  // namespace ssg::sim
