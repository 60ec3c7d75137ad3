// Physical sanity of the simulated cell (issue 6): each test drives the world the way
// the pipeline will and checks a measured number against a tolerance that means
// something for the scoop grasp. docs/sim.md, "Physical sanity", lists the numbers.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>

#include "box_box_guard.h"
#include "sim_test_rig.h"
#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

using testing::ArmRig;
using testing::GraspPose;
using testing::SolveHand;

const arm::JointVector kHome = (arm::JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();
// Where the table tests put the hand: joints well inside their limits, for 10 cm of
// slide or lift. 0.04 rad of nose-down pitch keeps link 6 (a 60 mm capsule about the
// flange axis, 52.5 mm above the scoop) off the table.
const Eigen::Vector3d kSite(0.70, -0.10, 0.0);
constexpr double kPitch = 0.04;

perception::PlacedObject Place(const std::string& name, double x, double y, double yaw = 0) {
  perception::PlacedObject p;
  p.object = name;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

int GeomId(const World& w, const char* name) { return mj_name2id(w.raw_model(), mjOBJ_GEOM, name); }

// [m] deepest penetration of any contact between two geoms (0 if none).
double Penetration(const World& w, int g1, int g2) {
  const mjData* d = w.raw_data();
  double deepest = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom1 == g1 && c.geom2 == g2) || (c.geom1 == g2 && c.geom2 == g1))
      deepest = std::max(deepest, -c.dist);
  }
  return deepest;
}

// [m] height of a box geom's lowest corner above z.
double LowestCornerAbove(const World& w, int geom, double z) {
  const mjData* d = w.raw_data();
  const mjModel* m = w.raw_model();
  const Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * geom);
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * geom);
  const Eigen::Map<const Eigen::Vector3d> h(m->geom_size + 3 * geom);
  double lowest = INFINITY;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(),
                                 k & 4 ? h.z() : -h.z());
    lowest = std::min(lowest, (c + R * corner).z());
  }
  return lowest - z;
}

double ScoopAngle(const World& w) {
  const mjModel* m = w.raw_model();
  return w.raw_data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "scoop_hinge")]];
}

// Total bend [rad] of a finger's hinges.
double FingerBend(const World& w, const char* side) {
  const mjModel* m = w.raw_model();
  double sum = 0;
  for (int k = 1; k <= 3; ++k) {
    const std::string name = std::string("finger_") + side + "_hinge_" + std::to_string(k);
    sum += w.raw_data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, name.c_str())]];
  }
  return sum;
}

WorldSpec TableSpec() {
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  WorldSpec spec;
  spec.q_initial_rad = SolveHand(
      robot,
      GraspPose(kSite + Eigen::Vector3d(0, 0, spec.scene.table.top_z_m + 0.02), {1, 0, 0}, kPitch));
  return spec;
}

// Tests that objects of every shape come to rest on the table and stay there.
TEST(PhysicsTest, ObjectsComeToRestWithoutDrift) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  spec.catalog = perception::ObjectCatalog::Load(SSG_SIM_TEST_CATALOG);
  spec.scene.objects = {Place("box", 0.75, -0.25, 0.3),   Place("water_bottle", 0.6, 0.3, -0.5),
                        Place("red_box", 0.95, 0.1, 1.0), Place("spray_bottle", 0.8, 0.25),
                        Place("apple", 1.0, -0.2),        Place("banana", 0.65, -0.35, 0.4),
                        Place("cbox", 1.05, 0.35, 0.7),   Place("teddy_bear", 1.0, -0.45)};
  World w(spec);
  const std::vector<ObjectState> placed = w.Objects();
  w.Step(500);
  const std::vector<ObjectState> settled = w.Objects();
  w.Step(2000);
  const std::vector<ObjectState> later = w.Objects();
  for (size_t i = 0; i < placed.size(); ++i) {
    const double settle =
        (settled[i].X_base_object.translation() - placed[i].X_base_object.translation()).norm();
    const double drift =
        (later[i].X_base_object.translation() - settled[i].X_base_object.translation()).norm();
    std::printf("%-14s settled %.4f mm, then drifted %.5f mm in 2 s, v %.1e m/s\n",
                placed[i].name.c_str(), 1e3 * settle, 1e3 * drift, later[i].v_base_mps.norm());
    // No bounce: the contacts' sink, and the round banana (a 34 mm capsule in a 33 mm
    // high box) rising 0.5 mm. A soft object (the plush bear) sinks into its springs:
    // at most as if its whole weight stood on one of them.
    const perception::ObjectSpec& o = spec.catalog.Get(spec.scene.objects[i].object);
    const double sink = o.soft ? o.mass_kg * 9.81 / o.soft->stiffness_npm : 0.0;
    // Its plush is damped (damping ratio 10: a time constant 2 x 10 x sqrt(m / k) of
    // 0.4 s on the bear's mass), so it is still sinking, slowly, at the end.
    EXPECT_LT(settle, 1e-3 + sink) << placed[i].name;
    EXPECT_LT(drift, 1e-3) << placed[i].name;
    EXPECT_LT(later[i].v_base_mps.norm(), o.soft ? 1e-3 : 1e-4) << placed[i].name;
  }
}

// Tests that boxes resting face to face on a large box stay at rest: MuJoCo's box-box
// collider returns a phantom contact for this scene (it launched the red box at 6 m/s
// off the first table model), which the guard drops, keeping the real ones.
TEST(PhysicsTest, BoxesRestOnALargeBox) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  spec.catalog = perception::ObjectCatalog::Parse(
      "objects:\n"
      "  - {name: slab, shape: box, size_m: [1.0, 1.2, 0.04], mass_kg: 50}\n"
      "  - {name: red_box, shape: box, size_m: [0.057, 0.126, 0.159], mass_kg: 0.061}\n"
      "  - {name: box, shape: box, size_m: [0.14, 0.18, 0.051], mass_kg: 0.063}\n",
      "physics_test");
  perception::PlacedObject red = Place("red_box", 0.85, 0.1, 1.0),
                           box = Place("box", 0.75, -0.2, 0.3);
  red.lift_m = box.lift_m = 0.04;  // on the slab
  spec.scene.objects = {Place("slab", 0.7, 0.0), red, box};
  const long dropped0 = internal::BoxBoxContactsDropped();
  World w(spec);
  const std::vector<ObjectState> placed = w.Objects();
  w.Step(2000);
  const std::vector<ObjectState> later = w.Objects();
  std::printf("phantom box-box contacts dropped: %ld\n",
              internal::BoxBoxContactsDropped() - dropped0);
  EXPECT_GT(internal::BoxBoxContactsDropped(), dropped0);
  for (size_t i = 0; i < placed.size(); ++i) {
    EXPECT_LT((later[i].X_base_object.translation() - placed[i].X_base_object.translation()).norm(),
              1e-3)
        << placed[i].name;
    EXPECT_LT(later[i].v_base_mps.norm(), 1e-4) << placed[i].name;
  }
}

// Tests that the wrist sensor reads the tool's weight at rest (2 %), pointing down in
// S, and the torque of that weight about S's origin, in two orientations.
TEST(PhysicsTest, WristSensorReadsTheGripperWeightAtRest) {
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  for (const arm::JointVector& q :
       {kHome, SolveHand(robot, GraspPose({0.7, -0.1, 0.2}, {1, 0, 0}))}) {
    WorldSpec spec;
    spec.q_initial_rad = q;
    World w(spec);
    w.Step(500);
    const ToolMassProperties tool = w.tool_mass_properties();
    const Eigen::Matrix3d R_BS = w.X_base_sensor().linear();
    const Eigen::Vector3d weight_S = R_BS.transpose() * Eigen::Vector3d(0, 0, -9.81 * tool.mass_kg);
    const auto ft = w.RawWrench();
    std::printf("f_S = [%.4f %.4f %.4f] N (weight %.4f N), tau_S = [%.4f %.4f %.4f] N*m\n", ft[0],
                ft[1], ft[2], weight_S.norm(), ft[3], ft[4], ft[5]);
    EXPECT_NEAR(tool.mass_kg, 0.72, 1e-9);
    EXPECT_LT((ft.head<3>() - weight_S).norm(), 0.02 * weight_S.norm());
    // About S's origin: the weight at the CoM (the fingers and scoop rest slightly
    // off their straight, model pose).
    EXPECT_LT((ft.tail<3>() - tool.p_S_com_m.cross(weight_S)).norm(), 0.01);
  }
}

// The scoop pressed on the table at 1 N, then slid 10 cm at 5 cm/s under the force loop.
void SlideTheScoop(bool implicit_integrator) {
  WorldSpec spec = TableSpec();
  spec.physics.implicit_integrator = implicit_integrator;
  World w(spec);
  ArmRig rig(&w);
  rig.Hold(0.3);
  rig.Tare();
  const double pressed = rig.Press(1.0, 3.0);
  const int plate = GeomId(w, "scoop_plate"), table = GeomId(w, "table_top");
  const double top = spec.scene.table.top_z_m;
  double deepest = 0, highest_gap = -INFINITY, n_sum = 0, f_sum = 0, n_sq = 0, level = 0, track = 0;
  int n = 0;
  const Eigen::Vector3d x0 = w.X_base_hand().translation();
  rig.MoveHand(
      {0.05, 0, 0}, 2.0, 0.3,
      [&] {
        if (w.time_s() < 3.7 + 0.5 || w.time_s() > 3.7 + 1.5) return;  // the steady part
        deepest = std::max(deepest, Penetration(w, plate, table));
        highest_gap = std::max(highest_gap, LowestCornerAbove(w, plate, top));
        const Eigen::Vector3d f_B = w.X_base_sensor().linear() * w.RawWrench().head<3>();
        n_sum += rig.NormalForce();
        n_sq += rig.NormalForce() * rig.NormalForce();
        f_sum += f_B.x();  // the tare has no x part: the hand is level in x
        // The plate's tilt from the table plane: hinge angle minus the hand's pitch.
        level = std::max(level, std::abs(ScoopAngle(w) - kPitch));
        track = std::max(track, (w.X_base_hand().translation() -
                                 rig.robot().CalcHandPose(rig.q_cmd()).translation())
                                    .norm());
        ++n;
      },
      1.0);
  const double slid = w.X_base_hand().translation().x() - x0.x();
  const double mean_n = n_sum / n, std_n = std::sqrt(n_sq / n - mean_n * mean_n);
  std::printf(
      "pressed %.3f N; sliding: N %.3f +- %.3f N, friction %.3f N (mu N = %.3f), deepest %.4f mm, "
      "lowest corner at most %.4f mm above the table, tilt %.4f rad, tracking %.4f mm, slid %.4f "
      "m\n",
      pressed, mean_n, std_n, -f_sum / n, 0.3 * mean_n, 1e3 * deepest, 1e3 * highest_gap, level,
      1e3 * track, slid);
  EXPECT_NEAR(pressed, 1.0, 0.1);
  EXPECT_NEAR(mean_n, 1.0, 0.1);
  EXPECT_LT(deepest, 0.5e-3);
  EXPECT_LT(highest_gap, 0.2e-3);
  EXPECT_NEAR(-f_sum / n, 0.3 * mean_n, 0.05);
  EXPECT_LT(level, 0.03);
  EXPECT_LT(track, 1e-3);
  EXPECT_NEAR(slid, 0.1 - 0.015, 0.005);  // 2 s at 5 cm/s less the two 0.3 s ramps
}

// Tests that the scoop pressed on the table at 1 N levels itself and slides 10 cm at
// 5 cm/s under the force loop without sinking in or leaving the table, with Coulomb
// friction, while the arm tracks its command.
TEST(PhysicsTest, ScoopSlidesOnTheTableAt1N) { SlideTheScoop(false); }
// The same with the notes' implicit integrator (PhysicsOptions::implicit_integrator).
TEST(PhysicsTest, ScoopSlidesOnTheTableAt1NImplicit) { SlideTheScoop(true); }

// Tests that the arm holds the hand within 1 mm of its command while the scoop presses
// 5 N on the table.
TEST(PhysicsTest, ArmTracksWithin1mmUnder5N) {
  const WorldSpec spec = TableSpec();
  World w(spec);
  ArmRig rig(&w);
  rig.Hold(0.3);
  rig.Tare();
  const double pressed = rig.Press(5.0, 2.5);
  const double error =
      (w.X_base_hand().translation() - rig.robot().CalcHandPose(rig.q_cmd()).translation()).norm();
  std::printf("pressed %.3f N, hand %.4f mm from its command\n", pressed, 1e3 * error);
  EXPECT_NEAR(pressed, 5.0, 0.25);
  EXPECT_LT(error, 1e-3);
}

// The hand pressed at 1 N on the table with an object lying on the scoop (and beyond
// it, on the table), its centre at `centre_in_hand` (x, y in {H}): what the scoop grasp
// leaves before the hand closes. The default is the 6 cm, 0.1 kg cube, centred.
struct ObjectOnScoop {
  ObjectOnScoop(const hand::FingerSetting& setting, const Eigen::Vector2d& centre_in_hand,
                const Eigen::Vector3d& size_m = Eigen::Vector3d(0.06, 0.06, 0.06),
                double mass_kg = 0.1) {
    WorldSpec spec = TableSpec();
    spec.fingers = setting;
    char yaml[256];
    std::snprintf(yaml, sizeof(yaml),
                  "objects:\n  - {name: thing, shape: box, size_m: [%g, %g, %g], mass_kg: %g, "
                  "friction: 0.5}\n",
                  size_m.x(), size_m.y(), size_m.z(), mass_kg);
    spec.catalog = perception::ObjectCatalog::Parse(yaml, "physics_test");
    spec.scene.objects = {Place("thing", 1.1, 0.4)};  // out of the way until put on the scoop
    world = std::make_unique<World>(spec);
    rig = std::make_unique<ArmRig>(world.get());
    rig->Hold(0.3);
    rig->Tare();
    rig->Press(1.0, 3.0);
    Eigen::Vector3d p =
        world->X_base_hand() * Eigen::Vector3d(centre_in_hand.x(), centre_in_hand.y(), 0.0);
    p.z() = spec.scene.table.top_z_m + spec.hand_physics.scoop_thickness_m + size_m.z() / 2 + 0.001;
    const Eigen::Quaterniond q(world->X_base_hand().linear() *
                               Eigen::AngleAxisd(kPitch, Eigen::Vector3d::UnitX()).matrix());
    const mjModel* m = world->raw_model();
    mjData* d = world->raw_data();
    const double pose[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    std::copy(pose, pose + 7, d->qpos + m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "object_0")]);
    mj_forward(m, d);
    rig->Hold(0.3);
  }
  std::unique_ptr<World> world;
  std::unique_ptr<ArmRig> rig;
};

// Tests that C1's fingers closing on a 6 cm, 0.1 kg cube lying on the scoop hold it
// through a 10 cm lift at 10 cm/s (the thesis's success criterion, section 4.2).
TEST(PhysicsTest, ClosedHandHoldsACubeThroughA10cmPerSecondLift) {
  const hand::HandGeometry g;
  ObjectOnScoop f({0.0, 0.0}, {g.mid_plane_x_m, 0.035});
  World& w = *f.world;
  // Close as the state machine of Fig. 3.20 does: fingers, then the scoop.
  w.SetServoGoal(gripper::Motor::kFinger, 4.0, 2.0);
  f.rig->Hold(1.0);
  w.SetServoGoal(gripper::Motor::kScoop, 2.5, 2.5);
  f.rig->Hold(0.5);
  const ServoState finger = w.Servo(gripper::Motor::kFinger);
  const Eigen::Isometry3d H0 = w.X_base_hand();
  const Eigen::Vector3d c0 = H0.inverse() * w.Objects()[0].X_base_object.translation();
  double worst = 0;
  f.rig->MoveHand({0, 0, 0.1}, 1.1, 0.05, [&] {
    const Eigen::Vector3d c =
        w.X_base_hand().inverse() * w.Objects()[0].X_base_object.translation();
    worst = std::max(worst, (c - c0).norm());
  });
  f.rig->Hold(0.5);
  const double rose = w.Objects()[0].X_base_object.translation().z() - (H0 * c0).z();
  const double hand_rose = w.X_base_hand().translation().z() - H0.translation().z();
  std::printf(
      "finger %.3f rad, %.3f N*m; hand rose %.4f m, cube %.4f m, cube moved in the hand %.4f mm\n",
      finger.position_rad, finger.load_nm, hand_rose, rose, 1e3 * worst);
  EXPECT_GT(hand_rose, 0.1);
  EXPECT_NEAR(rose, hand_rose, 0.005);
  EXPECT_LT(worst, 5e-3);
}

// Tests that the finger motor, closing C1 onto a long box under both fingers, pulls at
// its torque limit and no harder once they are stopped, and never turns faster than its
// no-load speed.
TEST(PhysicsTest, FingerMotorSaturatesAtItsTorqueLimit) {
  const hand::HandGeometry g;
  ObjectOnScoop f({0.0, 0.0}, {g.mid_plane_x_m, 0.078}, {0.10, 0.15, 0.07}, 1.0);
  World& w = *f.world;
  double fastest = 0;
  for (double limit : {1.2, 0.6}) {
    w.SetServoGoal(gripper::Motor::kFinger, 6.0, limit);
    // The stalled fingers settle into their joint limits and contacts over ~2 s.
    for (int k = 0; k < 2500; ++k) {
      w.Step(1);
      fastest = std::max(fastest, std::abs(w.Servo(gripper::Motor::kFinger).velocity_radps));
    }
    const ServoState s = w.Servo(gripper::Motor::kFinger);
    std::printf(
        "limit %.2f N*m: at %.3f rad (goal %.1f), %.3f rad/s, load %.4f N*m, fastest %.2f rad/s\n",
        limit, s.position_rad, s.goal_rad, s.velocity_radps, s.load_nm, fastest);
    EXPECT_NEAR(s.load_nm, limit, 0.02 * limit);
    EXPECT_LT(s.position_rad, s.goal_rad - 0.5);
    EXPECT_NEAR(s.torque_limit_nm, limit, 1e-12);
  }
  EXPECT_LE(fastest, 11.94 + 1e-9);
  // Beyond the stall torque the limit is clamped.
  w.SetServoGoal(gripper::Motor::kFinger, 6.0, 9.0);
  EXPECT_DOUBLE_EQ(w.Servo(gripper::Motor::kFinger).torque_limit_nm, 3.1);
}

// Tests the differential: with the left finger stopped on a long box (it bends down
// onto it, dovetail 0) the right one (bending outwards, pi/2) goes on closing, further
// than when both bend outwards freely; both free, they bend alike (one tension in both).
TEST(PhysicsTest, BlockedFingerLetsTheOtherGoOn) {
  const hand::HandGeometry g;
  const double x_left = g.mid_plane_x_m - g.finger_spacing_m / 2;
  struct Bends {
    double left_half, left, right_half, right;
  };
  auto close = [&](const hand::FingerSetting& setting, double box_x) {
    // In C1 the box's top is 27 mm under the open left finger, wherever its dovetail
    // puts it; for the free closing it lies 25 cm to the side, clear of both fingers.
    ObjectOnScoop f(setting, {box_x, 0.078}, {0.04, 0.15, 0.07 + g.dovetail_offset_m}, 1.0);
    f.world->SetServoGoal(gripper::Motor::kFinger, 3.0, 1.0);
    Bends b;
    f.rig->Hold(0.75);
    b.left_half = FingerBend(*f.world, "left");
    b.right_half = FingerBend(*f.world, "right");
    f.rig->Hold(0.75);
    b.left = FingerBend(*f.world, "left");
    b.right = FingerBend(*f.world, "right");
    return b;
  };
  const Bends free_b = close({-M_PI / 2, M_PI / 2}, x_left - 0.25);
  const Bends blocked = close({0.0, M_PI / 2}, x_left);
  std::printf(
      "both free: left %.3f rad, right %.3f rad; left on the box: left %.3f -> %.3f, "
      "right %.3f -> %.3f\n",
      free_b.left, free_b.right, blocked.left_half, blocked.left, blocked.right_half,
      blocked.right);
  EXPECT_NEAR(free_b.left, free_b.right, 0.05);
  // Stopped on the box, the left finger only creeps into its joint limits; the right
  // one goes on.
  EXPECT_LT(blocked.left - blocked.left_half, 0.15);
  EXPECT_GT(blocked.right - blocked.right_half, 2.5 * (blocked.left - blocked.left_half));
  EXPECT_GT(blocked.right, free_b.right + 0.5 * (free_b.left - blocked.left));
}

// Measures the steps per second of a full scene (the arm, the hand, three objects) on
// one core; the floor only catches a gross regression on a shared machine.
TEST(PhysicsTest, FullSceneSpeed) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  spec.catalog = perception::ObjectCatalog::Load(SSG_SIM_TEST_CATALOG);
  spec.scene = perception::Scene::Load(SSG_SIM_TEST_SCENE, spec.catalog);
  World w(spec);
  w.SetServoGoal(gripper::Motor::kFinger, 2.0, 1.0);
  w.Step(200);
  const auto t0 = std::chrono::steady_clock::now();
  w.Step(3000);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu objects: %.0f steps/s, %.1f x real time\n", spec.scene.objects.size(), 3000 / s,
              3.0 / s);
  ::testing::Test::RecordProperty("steps_per_s", static_cast<int>(3000 / s));
  EXPECT_GT(3000 / s, 2000.0);
}

}  // namespace
}  // namespace ssg::sim
