#include "ssg/sim/world.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "sim_test_rig.h"
#include "ssg/perception/ray_caster.h"

namespace ssg::sim {
namespace {

using testing::GraspPose;
using testing::SolveHand;

const arm::JointVector kHome = (arm::JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();

perception::ObjectCatalog Catalog() {
  return perception::ObjectCatalog::Parse(
      "objects:\n"
      "  - {name: cube, shape: box, size_m: [0.06, 0.06, 0.06], mass_kg: 0.1, friction: 0.5}\n"
      "  - {name: can, shape: cylinder, axis: h, size_m: [0.066, 0.066, 0.12], mass_kg: 0.35}\n"
      "  - {name: ball, shape: sphere, size_m: [0.07, 0.07, 0.07], mass_kg: 0.06}\n"
      "  - {name: bar, shape: capsule, axis: l, size_m: [0.03, 0.15, 0.03], mass_kg: 0.05}\n"
      "  - {name: egg, shape: ellipsoid, size_m: [0.05, 0.07, 0.04], mass_kg: 0.05}\n",
      "world_test");
}

perception::PlacedObject Place(const std::string& name, double x, double y, double yaw = 0) {
  perception::PlacedObject p;
  p.object = name;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

WorldSpec SceneSpec() {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  spec.catalog = Catalog();
  spec.scene.objects = {Place("cube", 0.75, -0.25, 0.3), Place("can", 0.85, 0.25),
                        Place("ball", 1.0, 0.0),         Place("bar", 0.95, -0.3, 1.0),
                        Place("egg", 0.6, 0.35, -0.4),   Place("cube", 1.05, 0.3)};
  return spec;
}

// Tests that the MJCF's arm is the URDF's: {H} and S where ssg::arm's forward kinematics
// puts them, at several joint vectors.
TEST(WorldTest, KinematicsAreTheUrdfs) {
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  for (const arm::JointVector& q :
       {kHome, arm::JointVector::Zero().eval(),
        (arm::JointVector() << 0.5, 0.9, -0.4, -1.4, 0.8, -1.0, 2.0).finished()}) {
    WorldSpec spec;
    spec.q_initial_rad = q;
    World w(spec);
    EXPECT_LT((w.X_base_hand().translation() - robot.CalcHandPose(q).translation()).norm(), 1e-9);
    EXPECT_TRUE(w.X_base_hand().linear().isApprox(robot.CalcHandPose(q).linear(), 1e-9));
    const Eigen::Isometry3d flange = robot.CalcFlangePose(q);
    EXPECT_LT((w.X_base_sensor().translation() - flange.translation()).norm(), 1e-9);
    EXPECT_TRUE(w.X_base_sensor().linear().isApprox(flange.linear(), 1e-9));
    EXPECT_EQ(w.q(), q);
  }
}

// Tests that the tool below the sensor is the URDF's adapter and gripper: 0.72 kg, CoM
// 82.5 mm down the flange axis, 29 mm off it (the numbers the compensator of
// docs/control.md reads from the URDF).
TEST(WorldTest, ToolMassIsTheUrdfs) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  World w(spec);
  const ToolMassProperties t = w.tool_mass_properties();
  EXPECT_NEAR(t.mass_kg, 0.72, 1e-9);
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  const auto& links = robot.bodies()[arm::kNumJoints].links;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_7_S = Eigen::Isometry3d::Identity();
  for (const auto& l : links) {
    if (l.name == "ft_sensor") X_7_S = l.X_body_link;
    if (l.name == "ssg_adapter" || l.name == "ssg_hand")
      moment += l.mass_kg * (l.X_body_link * l.p_link_com_m);
  }
  const Eigen::Vector3d urdf_com = X_7_S.inverse() * (moment / 0.72);
  EXPECT_NEAR(urdf_com.z(), 0.0825, 1e-4);
  EXPECT_LT((t.p_S_com_m - urdf_com).norm(), 1e-9);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(t.I_com_S_kgm2);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(WorldTest, MjcfNamesTheModelsItComesFrom) {
  WorldSpec spec = SceneSpec();
  const std::string xml = BuildMjcf(spec);
  EXPECT_NE(xml.find("iiwa7_ssg.urdf"), std::string::npos);
  EXPECT_NE(xml.find("<pulley divisor=\"1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("cone=\"elliptic\""), std::string::npos);
  EXPECT_NE(xml.find("<!-- cube#2 -->"), std::string::npos);
  EXPECT_NE(xml.find("integrator=\"Euler\""), std::string::npos);
  World w(spec);
  EXPECT_EQ(w.mjcf(), xml);
  spec.physics.implicit_integrator = true;
  EXPECT_NE(BuildMjcf(spec).find("integrator=\"implicit\""), std::string::npos);
}

TEST(WorldTest, ObjectsAreNamedAndPlacedAsTheScene) {
  const WorldSpec spec = SceneSpec();
  World w(spec);
  const std::vector<ObjectState> objects = w.Objects();
  ASSERT_EQ(objects.size(), 6u);
  EXPECT_EQ(objects[0].name, "cube#1");
  EXPECT_EQ(objects[1].name, "can");
  EXPECT_EQ(objects[5].name, "cube#2");
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& placed = spec.scene.objects[i];
    const Eigen::Isometry3d X =
        perception::PlacedObjectPose(placed, spec.catalog.Get(placed.object), spec.scene.table);
    EXPECT_LT((objects[i].X_base_object.translation() - X.translation()).norm(), 1e-9) << i;
    EXPECT_TRUE(objects[i].X_base_object.linear().isApprox(X.linear(), 1e-9)) << i;
  }
}

// Tests that the same spec and seed give the same trajectory to the bit (arm motion,
// hand closing, contacts, sensor noise), and another seed other noise.
TEST(WorldTest, SameSeedSameTrajectoryToTheBit) {
  auto run = [](uint64_t seed) {
    WorldSpec spec = SceneSpec();
    spec.seed = seed;
    spec.ft_noise_n = 0.1;
    World w(spec);
    w.SetServoGoal(gripper::Motor::kFinger, 3.0, 1.5);
    arm::JointVector q = kHome;
    std::vector<double> trace;
    for (int k = 0; k < 400; ++k) {
      q[0] = kHome[0] + 0.2 * std::sin(k * 0.005);
      w.CommandJoints(q, arm::JointVector::Zero());
      w.Step(1);
      const mjData* d = w.raw_data();
      trace.insert(trace.end(), d->qpos, d->qpos + w.raw_model()->nq);
      const auto ft = w.RawWrench();
      trace.insert(trace.end(), ft.data(), ft.data() + 6);
    }
    return trace;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(WorldTest, UnknownObjectIsRefusedWithItsName) {
  WorldSpec spec = SceneSpec();
  spec.scene.objects.push_back(Place("teapot", 0.7, 0.0));
  try {
    World w(spec);
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("'teapot' is not in the catalog"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("cube"), std::string::npos) << e.what();
  }
}

TEST(WorldTest, BadSpecValuesAreRefusedNamingTheField) {
  WorldSpec spec;
  spec.physics.timestep_s = 0.0;
  EXPECT_THROW(World{spec}, SimError);
  spec = WorldSpec();
  spec.q_initial_rad[1] = 3.0;  // beyond joint 2's 120 deg
  try {
    World w(spec);
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 2"), std::string::npos) << e.what();
  }
  spec = WorldSpec();
  spec.hand.finger_spacing_m = -1;
  EXPECT_THROW(World{spec}, SimError);
  spec = WorldSpec();
  spec.finger_servo.stall_torque_nm = std::nan("");
  try {
    World w(spec);
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("finger_servo.stall_torque_nm"), std::string::npos)
        << e.what();
  }
}

TEST(WorldTest, NanJointCommandIsRefusedAndIgnored) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  World w(spec);
  arm::JointVector q = kHome;
  q[3] = std::nan("");
  try {
    w.CommandJoints(q, arm::JointVector::Zero());
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 4"), std::string::npos) << e.what();
  }
  w.Step(200);
  EXPECT_LT((w.q() - kHome).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_THROW(w.SetServoGoal(gripper::Motor::kScoop, std::nan(""), 1.0), SimError);
  EXPECT_THROW(w.Step(-1), SimError);
}

// Tests that targets beyond the joint limits are clamped: the arm stops at the limit.
TEST(WorldTest, JointTargetsAreClampedToTheLimits) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  World w(spec);
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  arm::JointVector q = kHome;
  q[6] = 10.0;
  for (int k = 0; k < 3000; ++k) {
    // Ramp within the joint's speed so the servo tracks.
    arm::JointVector target = kHome;
    target[6] = std::min(q[6], kHome[6] + 3.0 * k * 0.001);
    w.CommandJoints(target, arm::JointVector::Zero());
    w.Step(1);
  }
  EXPECT_NEAR(w.q()[6], robot.upper_limits()[6], 1e-3);
}

// Tests that the joint servo follows a fast motion: joint 2 through 0.8 rad at 0.8 x its
// 1.71 rad/s limit (2 rad/s^2 ramps, as the planner's trajectories). The servo's D term
// is the joints' damping; with the effort limit on the actuator's share (kd qd_d) the
// arm could not pass effort / kd, 0.44 rad/s at this joint, and fell 0.13-0.63 rad
// behind the planner's trajectories at 0.4-0.5 x the limits.
TEST(WorldTest, JointServoFollowsAFastMotion) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  World w(spec);
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  const double v = 0.8 * robot.velocity_limits()[1], a = 2.0, dist = 0.8;
  const double t_ramp = v / a, t_cruise = (dist - v * t_ramp) / v, t_end = 2 * t_ramp + t_cruise;
  double max_lag = 0, max_speed = 0;
  arm::JointVector target = kHome, speed = arm::JointVector::Zero();
  for (int k = 0; k <= static_cast<int>(t_end * 1000) + 300; ++k) {
    const double t = std::min(k * 1e-3, t_end);
    double s, sd;  // trapezoid: position and speed along the motion
    if (t < t_ramp) {
      s = 0.5 * a * t * t, sd = a * t;
    } else if (t < t_ramp + t_cruise) {
      s = 0.5 * a * t_ramp * t_ramp + v * (t - t_ramp), sd = v;
    } else {
      const double r = t_end - t;
      s = dist - 0.5 * a * r * r, sd = a * r;
    }
    target[1] = kHome[1] + s;
    speed[1] = sd;
    w.CommandJoints(target, speed);
    w.Step(1);
    max_lag = std::max(max_lag, std::abs(target[1] - w.q()[1]));
    max_speed = std::max(max_speed, std::abs(w.qd()[1]));
    ASSERT_LE(w.tau().cwiseAbs().maxCoeff(), 176.0 + 1e-6) << "beyond the effort limit";
  }
  EXPECT_NEAR(max_speed, v, 0.05 * v);
  EXPECT_LT(max_lag, 0.02) << "rad behind the commanded motion";
  EXPECT_NEAR(w.q()[1], kHome[1] + dist, 1e-3);
}

TEST(WorldTest, FingerSettingChangesOnlyWithTheHandOpen) {
  WorldSpec spec;
  spec.q_initial_rad = kHome;
  World w(spec);
  w.SetServoGoal(gripper::Motor::kFinger, 2.0, 1.0);
  w.Step(500);
  try {
    w.SetFingerSetting({M_PI / 2, -M_PI / 2});
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("finger servo"), std::string::npos) << e.what();
  }
  EXPECT_EQ(w.finger_setting().theta_left_rad, 0.0);
  w.SetServoGoal(gripper::Motor::kFinger, 0.0, 1.0);
  w.Step(1000);
  w.SetFingerSetting({M_PI / 2, -M_PI / 2});
  EXPECT_EQ(w.finger_setting().theta_left_rad, M_PI / 2);
}

// Sum of the bends of one finger's hinges (negative: bent back, away from its bend direction).
double FingerBend(const World& w, const std::string& side) {
  const mjModel* m = w.raw_model();
  double sum = 0;
  for (int k = 1; k <= 3; ++k) {
    const std::string name = "finger_" + side + "_hinge_" + std::to_string(k);
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    EXPECT_GE(j, 0) << side << " hinge " << k;
    if (j >= 0) sum += w.raw_data()->qpos[m->jnt_qposadr[j]];
  }
  return sum;
}

// Tests the finger tendon's play (HandPhysics::finger_tendon_slack_m, docs/arm.md "Objects
// wider than the open fingers"): an object pushing both open fingertips apart (0.05 N
// each, against their bend direction) bends both back only when the rope has play; taut,
// the differential lets one finger bend back only as far as the other bends forward.
TEST(WorldTest, FingerTendonSlackLetsBothOpenFingersBendBack) {
  double bent_back[2] = {0, 0};
  for (int with_slack = 0; with_slack < 2; ++with_slack) {
    WorldSpec spec;
    spec.q_initial_rad = kHome;
    spec.hand_physics.finger_tendon_slack_m = with_slack ? 0.003 : 0.0;
    World w(spec);
    const mjModel* m = w.raw_model();
    const int tendon = mj_name2id(m, mjOBJ_TENDON, "finger_tendon");
    w.Step(300);
    const double before = FingerBend(w, "left") + FingerBend(w, "right");
    const Eigen::Vector3d push = w.X_base_hand().linear().col(2) * 0.05;  // C1: bend is -z
    for (const char* body : {"finger_left_4", "finger_right_4"}) {
      const int b = mj_name2id(m, mjOBJ_BODY, body);
      ASSERT_GE(b, 0) << body;
      for (int i = 0; i < 3; ++i) w.raw_data()->xfrc_applied[6 * b + i] = push[i];
    }
    w.Step(1000);
    bent_back[with_slack] = before - (FingerBend(w, "left") + FingerBend(w, "right"));
    EXPECT_LE(w.raw_data()->ten_length[tendon], m->tendon_range[2 * tendon + 1] + 1e-4);
    std::printf("slack %.3f m: both fingers bent back by %.4f rad in all (left %.4f, right %.4f)\n",
                spec.hand_physics.finger_tendon_slack_m, bent_back[with_slack],
                FingerBend(w, "left"), FingerBend(w, "right"));
  }
  EXPECT_LT(bent_back[0], 0.02) << "taut: the rope holds the pair";
  EXPECT_GT(bent_back[1], 0.1) << "with play both bend back";
}

TEST(WorldTest, FingerTendonSlackOutsideItsRangeIsRefused) {
  for (double slack : {-0.001, 0.03}) {
    WorldSpec spec;
    spec.hand_physics.finger_tendon_slack_m = slack;
    try {
      World w(spec);
      ADD_FAILURE() << "slack " << slack << " accepted";
    } catch (const SimError& e) {
      EXPECT_NE(std::string(e.what()).find("finger_tendon_slack_m"), std::string::npos) << e.what();
    }
  }
}

// Tests the reference points of section 3.2 on the open hand against the kinematic hand
// model (fingers straight in the grasp orientation thanks to the pre-tilt), and that a
// new dovetail setting turns the bending plane: C3's fingertips close along x.
TEST(WorldTest, ReferencePointsFollowTheDovetails) {
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  WorldSpec spec;
  spec.q_initial_rad = SolveHand(robot, GraspPose({0.7, -0.1, 0.2}, {1, 0, 0}));
  World w(spec);
  w.Step(300);
  const hand::HandModel model(spec.hand);
  for (hand::Side side : {hand::Side::kLeft, hand::Side::kRight}) {
    const Eigen::Vector3d tip =
        w.ReferencePointInHand(side == hand::Side::kLeft ? hand::ReferencePoint::kLeftTip
                                                         : hand::ReferencePoint::kRightTip);
    EXPECT_LT((tip - model.Finger(side, 0.0, 0.0).tip_m).norm(), 0.001);
  }
  const Eigen::Vector3d edge = w.ReferencePointInHand(hand::ReferencePoint::kScoopEdge);
  const double psi = spec.hand_physics.scoop_rest_rad;
  EXPECT_LT(
      (edge - Eigen::Vector3d(spec.hand.mid_plane_x_m, 0.07 * std::cos(psi), 0.07 * std::sin(psi)))
          .norm(),
      0.001);

  w.SetFingerSetting({M_PI / 2, -M_PI / 2});
  w.Step(300);
  const Eigen::Vector3d left0 = w.ReferencePointInHand(hand::ReferencePoint::kLeftTip);
  w.SetServoGoal(gripper::Motor::kFinger, 1.0, 1.0);
  w.Step(500);
  const Eigen::Vector3d d = w.ReferencePointInHand(hand::ReferencePoint::kLeftTip) - left0;
  EXPECT_GT(d.x(), 0.01);                   // the left finger bends towards +x
  EXPECT_LT(std::abs(d.z()), 0.2 * d.x());  // in the horizontal plane
}

// Tests the ray caster against the closed-form caster of ssg::perception on the same
// scene: distances, normals (exact per primitive) and the body hit, over a grid of rays
// from the thesis's camera position; safe from several threads.
TEST(WorldTest, RayCasterAgreesWithTheAnalyticCaster) {
  WorldSpec spec = SceneSpec();
  spec.scene.objects.pop_back();
  spec.q_initial_rad = (arm::JointVector() << 2.5, 0.3, 0, -1.0, 0, 1.0, 0).finished();  // away
  World w(spec);
  perception::AnalyticRayCaster analytic;
  analytic.AddScene(spec.scene, spec.catalog);
  const Eigen::Vector3d eye(1.42, -0.19, 0.66);
  int compared = 0, normals_ok = 0, bodies_ok = 0;
  const mjModel* m = w.raw_model();
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      const Eigen::Vector3d target(0.5 + 0.65 * i / 39.0, -0.45 + 0.9 * j / 39.0, 0.0);
      const Eigen::Vector3d dir = (target - eye).normalized();
      perception::RayHit a, b;
      const bool ha = analytic.Cast(eye, dir, 4.0, &a);
      const bool hb = w.caster().Cast(eye, dir, 4.0, &b);
      ASSERT_EQ(ha, hb) << i << " " << j;
      if (!ha) continue;
      ++compared;
      EXPECT_NEAR(a.distance_m, b.distance_m, 2e-3) << i << " " << j;
      normals_ok += a.normal.dot(b.normal) > 0.99;
      // Analytic: 0 = table, k = object k-1. MuJoCo: the world body, object bodies.
      const std::string name = mj_id2name(m, mjOBJ_BODY, b.body);
      bodies_ok += a.body == 0 ? name == "world" : name == "object_" + std::to_string(a.body - 1);
    }
  }
  EXPECT_GT(compared, 1500);
  // Round cylinders against elliptic sections and edges hit at grazing angles differ.
  EXPECT_GT(normals_ok, 0.98 * compared);
  EXPECT_GT(bodies_ok, 0.99 * compared);

  std::vector<std::thread> threads;
  std::vector<double> sums(4, 0.0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      perception::RayHit h;
      for (int k = 0; k < 2000; ++k)
        if (w.caster().Cast(eye, (Eigen::Vector3d(0.8, 0.001 * k - 1.0, 0) - eye).normalized(), 4.0,
                            &h))
          sums[t] += h.distance_m;
    });
  }
  for (auto& t : threads) t.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(sums[t], sums[0]);
}

}  // namespace
}  // namespace ssg::sim
