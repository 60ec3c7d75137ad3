#include "ssg/sim/closure_tracking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

namespace ssg::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// One simulated closing per configuration, shared by the tests of a process (a world
// and its closing take ~0.1 s).
const SimulatedClosureSignature& Simulated(const std::string& name) {
  static std::map<std::string, SimulatedClosureSignature> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    static const WorldSpec spec = FreeSpaceWorldSpec();
    it = cache.emplace(name, SimulateClosureSignature(spec, *hand::FindConfiguration(name))).first;
  }
  return it->second;
}

hand::ClosureSignature Kinematic(const std::string& name) {
  const hand::NamedConfiguration c = *hand::FindConfiguration(name);
  return hand::ComputeClosureSignature(hand::HandModel(), c.setting, c.reference_points);
}

bool IsFingerPoint(hand::ReferencePoint p) { return p != hand::ReferencePoint::kScoopEdge; }

hand::Side SideOf(hand::ReferencePoint p) {
  return p == hand::ReferencePoint::kLeftTip || p == hand::ReferencePoint::kLeftPhalanx4
             ? hand::Side::kLeft
             : hand::Side::kRight;
}

// [m] backbone length from the finger base to the reference point.
double ReachAlongFinger(const hand::HandGeometry& g, hand::ReferencePoint p) {
  const bool tip = p == hand::ReferencePoint::kLeftTip || p == hand::ReferencePoint::kRightTip;
  return g.FingerLength() - (tip ? 0.0 : 0.5 * g.rigid_length_m);
}

class ClosureTrackingTest : public ::testing::TestWithParam<std::string> {};

// Tests that the simulated closing is tracked open to closed: one track of 41 finite
// samples per reference point of the configuration, starting where the open hand is,
// the finger servo at the state machine's closing position with no contact taken (the
// fingers close free: nothing stalls them) and the scoop never wound; the fit of the
// tracks has the rank the kinematic model's has (3 points: 9, C2's 2 points: 6).
TEST_P(ClosureTrackingTest, TracksAreTheConfigurationsPointsOpenToClosed) {
  const SimulatedClosureSignature& s = Simulated(GetParam());
  const hand::NamedConfiguration& c = s.configuration;
  const hand::HandModel model;
  const hand::ClosureTracks kin = model.TrackClosure(c.setting, c.reference_points, 41);
  ASSERT_EQ(s.closure.tracks.points_m.size(), c.reference_points.size());
  EXPECT_EQ(s.closure.tracks.names, kin.names);
  for (size_t k = 0; k < c.reference_points.size(); ++k) {
    const auto& track = s.closure.tracks.points_m[k];
    ASSERT_EQ(track.size(), 41u);
    for (const auto& p : track) ASSERT_TRUE(p.allFinite());
    // The open fingers are straight (spring pre-tilt); the scoop hangs 8.6° tip down in
    // free space while the kinematic model's lies at z = 0 (docs/sim.md).
    const double open_tolerance = IsFingerPoint(c.reference_points[k]) ? 0.001 : 0.011;
    EXPECT_LT((track.front() - kin.points_m[k].front()).norm(), open_tolerance)
        << s.closure.tracks.names[k];
  }
  EXPECT_NEAR(s.closure.finger.position_rad,
              gripper::GripperStateMachine::Params{}.finger_closed_rad, 0.05);
  EXPECT_LT(s.closure.finger.load_nm,
            0.5 * gripper::GripperStateMachine::Params{}.contact_torque_nm);
  EXPECT_FALSE(s.closure.contact_detected);
  EXPECT_EQ(s.closure.final_state, gripper::GripperState::kFlexing);
  EXPECT_LT(std::abs(s.closure.scoop.position_rad), 0.01);
  EXPECT_GT(s.closure.settle_time_s, 0.3);  // 4 rad at the torque-limited servo speed
  EXPECT_LT(s.closure.settle_time_s, 2.0);
  EXPECT_EQ(s.signature.fit.rank, hand::ComputeClosureSignature(kin).fit.rank);
}

// Tests that the tracks are not degenerate: every finger point travels 2 cm or more and
// never farther from its finger base than the backbone is long (an inextensible chain);
// the scoop edge, whose motor is not wound, stays within 1 mm; the three points of C1
// and C3 span a triangle open and closed, C2's two points stay apart.
TEST_P(ClosureTrackingTest, FingerPointsTravelAPlausibleDistance) {
  const SimulatedClosureSignature& s = Simulated(GetParam());
  const hand::HandModel model;
  const auto& refs = s.configuration.reference_points;
  const auto& tracks = s.closure.tracks.points_m;
  for (size_t k = 0; k < refs.size(); ++k) {
    const auto& t = tracks[k];
    const double travel = (t.back() - t.front()).norm();
    if (!IsFingerPoint(refs[k])) {
      EXPECT_LT(travel, 0.001) << "scoop edge";
      continue;
    }
    EXPECT_GT(travel, 0.02) << s.closure.tracks.names[k];
    const Eigen::Vector3d base = model.FingerBase(SideOf(refs[k]));
    const double reach = ReachAlongFinger(model.geometry(), refs[k]);
    for (const auto& p : t)
      EXPECT_LT((p - base).norm(), reach + 0.001) << s.closure.tracks.names[k];
  }
  for (size_t j : {size_t{0}, tracks[0].size() - 1}) {
    if (refs.size() == 3) {
      const double area =
          0.5 * (tracks[1][j] - tracks[0][j]).cross(tracks[2][j] - tracks[0][j]).norm();
      EXPECT_GT(area, 1e-3) << "sample " << j;  // [m^2] at least 10 cm^2
    } else {
      EXPECT_GT((tracks[1][j] - tracks[0][j]).norm(), 0.02) << "sample " << j;
    }
  }
}

// Tests that the fitted direction is a unit vector and o_h lies inside the hand's
// bounding box in front of the palm: across the wrist's width, between the palm face
// and the open fingertips, between the hanging scoop and the top of the wrist.
TEST_P(ClosureTrackingTest, DirectionIsUnitAndApplicationPointInsideTheHand) {
  const SimulatedClosureSignature& s = Simulated(GetParam());
  const hand::HandGeometry g;
  EXPECT_NEAR(s.signature.direction.norm(), 1.0, 1e-12);
  const Eigen::Vector3d& o = s.signature.application_point_m;
  EXPECT_GT(o.x(), g.mid_plane_x_m - 0.5 * g.wrist_width_m);
  EXPECT_LT(o.x(), g.mid_plane_x_m + 0.5 * g.wrist_width_m);
  EXPECT_GT(o.y(), 0.0);
  EXPECT_LT(o.y(), g.FingerLength());
  EXPECT_GT(o.z(), -g.scoop_length_m * std::sin(0.35));  // the scoop hinge's lowest
  EXPECT_LT(o.z(), g.wrist_height_m);
}

INSTANTIATE_TEST_SUITE_P(ThesisConfigurations, ClosureTrackingTest,
                         ::testing::Values("C1", "C2", "C3"));

// Tests the simulated closure signature against the kinematic model's where both close
// the fingers without one blocking the other: C2 (nothing touches in either) and C1
// (the kinematic fingers stop on the scoop's front edge; the simulated ones pass over
// the scoop, which hangs 10 mm lower in free space). Measured 3.6° / 7.7 mm (C1) and
// 4.3° / 14.6 mm (C2). C2's 4.3° is the differential's unequal bending (the up-bending
// left finger's hinges end at 1.04, 1.00, 0.93 rad, the right's at 0.80, 0.83, 0.88;
// the kinematic model bends all six by 0.934): the kinematic model with the simulated
// hinge angles gives the simulated direction within 1.1°. 10° is over twice that and
// below the 15° of the thesis comparison; o_h within 20 mm, the two models weighting
// the closing's samples differently (docs/hand.md).
TEST(ClosureTrackingCompareTest, SimulatedAgreesWithKinematicWhereNothingBlocksTheFingers) {
  for (const std::string name : {"C1", "C2"}) {
    const hand::ClosureSignature sim = Simulated(name).signature;
    const hand::ClosureSignature kin = Kinematic(name);
    EXPECT_LT(hand::AxisAngle(sim.direction, kin.direction), 10 * kDeg) << name;
    EXPECT_LT((sim.application_point_m - kin.application_point_m).norm(), 0.020) << name;
  }
}

// Tests the disagreement of C3, which is physics, not noise: the kinematic model stops
// both fingers where they meet (13 % of their bend: a pinch along x, v_CS = x), the
// simulated fingertips meet at about 0.2 rad of bend and slide past each other, one
// finger curling inside the other: the tips cross the mid-plane, the inner tip ends
// near the palm, and v_CS turns to (±0.71, -0.58, -0.40), 45° from the kinematic
// model's. Which finger goes inside depends on the pose of the hand (a mirror in x);
// the angles to the kinematic model and to Table 3.3 do not.
TEST(ClosureTrackingCompareTest, C3FingersSlidePastEachOtherWhereTheKinematicModelStopsThem) {
  const SimulatedClosureSignature& s = Simulated("C3");
  const auto& tracks = s.closure.tracks.points_m;  // left tip, right tip, scoop edge
  const Eigen::Vector3d left = tracks[0].back(), right = tracks[1].back();
  EXPECT_GT(left.x(), right.x());  // crossed: they started 67 mm apart, left at -x
  EXPECT_LT(std::min(left.y(), right.y()), 0.06);
  const hand::ClosureTracks kin =
      hand::HandModel().TrackClosure(s.configuration.setting, s.configuration.reference_points, 41);
  EXPECT_GT(kin.points_m[0].back().y(), 0.13);  // stopped nearly straight
  EXPECT_LT(kin.points_m[0].back().x(), kin.points_m[1].back().x());

  const Eigen::Vector3d& v = s.signature.direction;
  // Measured with the 15 mm dovetail offset and the axes at 82 mm (docs/hand.md):
  // 0.71, -0.54, -0.44.
  EXPECT_NEAR(std::abs(v.x()), 0.71, 0.03);
  EXPECT_NEAR(v.y(), -0.54, 0.03);
  EXPECT_NEAR(v.z(), -0.44, 0.03);
  EXPECT_NEAR(hand::AxisAngle(v, Kinematic("C3").direction), 44.4 * kDeg, 3 * kDeg);
  EXPECT_NEAR(hand::AxisAngle(v, hand::ThesisTable33()[2].v_cs), 56.3 * kDeg, 3 * kDeg);
}

// Tests that the free closing never looks like a contact to the gripper's state
// machine, so closing with the finger servo alone gives the same tracks to the bit.
TEST(ClosureTrackingCompareTest, FingersOnlyDriveEqualsTheStateMachineInFreeSpace) {
  ClosureTrackingOptions fingers_only;
  fingers_only.drive = ClosingDrive::kFingersOnly;
  const SimulatedClosureSignature a =
      SimulateClosureSignature(FreeSpaceWorldSpec(), *hand::FindConfiguration("C1"), fingers_only);
  const SimulatedClosureSignature& b = Simulated("C1");
  EXPECT_EQ(a.closure.tracks.points_m, b.closure.tracks.points_m);
}

TEST(ClosureTrackingOptionsTest, BadOptionsAreRefusedNamingTheOption) {
  const WorldSpec spec = FreeSpaceWorldSpec();
  const hand::FingerSetting c1;
  auto refused = [&](ClosureTrackingOptions o, const std::string& what) {
    try {
      TrackSimulatedClosure(spec, c1, hand::DefaultReferencePoints(), o);
      ADD_FAILURE() << "expected SimError for " << what;
    } catch (const SimError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  ClosureTrackingOptions o;
  o.samples = 1;
  refused(o, "samples");
  o = {};
  o.settle_window_s = 0;
  refused(o, "settle_window_s");
  o = {};
  o.timeout_s = 0.05;  // a closing takes 0.6 s
  refused(o, "did not settle");
  EXPECT_THROW(TrackSimulatedClosure(spec, c1, {}, {}), SimError);
  EXPECT_THROW(FreeSpaceWorldSpec({}, FreeSpaceHandPose({0.3, 0.0, 0.3})), SimError);
}

}  // namespace
}  // namespace ssg::sim
