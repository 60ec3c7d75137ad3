// MujocoSnapshotCaster against mj_ray: per primitive on a small model, per pixel on the
// cell (World, three objects, the arm at q_home).
#include "mujoco_snapshot_caster.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ssg/perception/depth_camera.h"
#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

namespace sp = ssg::perception;

const arm::JointVector kHome = (arm::JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished();

// One geom of every type the snapshot stands in for, posed off-axis, plus what mj_ray
// does not see: an invisible geom and a collision-only one (group 3) in front of them.
constexpr const char* kPrimitives = R"(
<mujoco>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.1 0 0  0 0.08 0  0.1 0.08 0  0 0 0.06  0.1 0 0.06  0 0.08 0.06  0.1 0.08 0.06"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="1.5 1.5 0.1" pos="0 0 -0.2"/>
    <body name="b_box" pos="0.0 0.3 0.1" euler="0.3 0.2 0.5"><geom type="box" size="0.05 0.07 0.03"/></body>
    <body name="b_sphere" pos="0.0 -0.3 0.05"><geom type="sphere" size="0.06"/></body>
    <body name="b_capsule" pos="0.3 0.0 0.1" euler="1.0 0.4 0"><geom type="capsule" size="0.03 0.08"/></body>
    <body name="b_cylinder" pos="-0.3 0.0 0.0" euler="0.2 1.1 0.3"><geom type="cylinder" size="0.04 0.06"/></body>
    <body name="b_ellipsoid" pos="0.3 0.3 0.0" euler="0.5 0.1 0.9"><geom type="ellipsoid" size="0.07 0.04 0.03"/></body>
    <body name="b_mesh" pos="-0.3 -0.3 0.0" euler="0.1 0.2 0.7"><geom type="mesh" mesh="wedge"/></body>
    <body name="b_two" pos="-0.3 0.3 0.0">
      <geom type="box" size="0.02 0.02 0.02" pos="0.05 0 0"/>
      <geom type="sphere" size="0.03" pos="-0.05 0 0.02"/>
    </body>
    <body name="ghosts" pos="0 0 0.6">
      <geom type="box" size="0.5 0.5 0.01" rgba="1 0 0 0"/>
      <geom type="box" size="0.5 0.5 0.01" pos="0 0 0.05" group="3"/>
    </body>
  </worldbody>
</mujoco>)";

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit Model(const std::string& xml) {
    char path[] = "/tmp/ssg_snapshot_XXXXXX.xml";
    const int fd = mkstemps(path, 4);
    EXPECT_GE(fd, 0);
    close(fd);
    std::ofstream(path) << xml;
    char error[1000] = "";
    m = mj_loadXML(path, nullptr, error, sizeof(error));
    std::remove(path);
    EXPECT_NE(m, nullptr) << error;
    if (m == nullptr) return;
    d = mj_makeData(m);
    mj_forward(m, d);
  }
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// Tests that every primitive, the finite plane and a box-shaped mesh cast like mj_ray
// to the micrometre, with the same body id, over a fan of rays from above; that the
// invisible and collision-only geoms are left out, as World::caster() leaves them out;
// and that the direction bins of a viewpoint change no hit of a ray cast from it.
TEST(MujocoSnapshotCasterTest, EveryGeomTypeAgreesWithMjRay) {
  Model model(kPrimitives);
  ASSERT_NE(model.m, nullptr);
  const Eigen::Vector3d eye(0.9, -0.7, 1.2);
  MujocoSnapshotCaster caster, binned;
  caster.Update(model.m, model.d);
  binned.Update(model.m, model.d, eye);
  EXPECT_EQ(caster.num_shapes(), 9u);  // the ghosts are not among them
  EXPECT_EQ(caster.num_skipped(), 0u);
  mjtByte groups[mjNGROUP];
  for (int i = 0; i < mjNGROUP; ++i) groups[i] = i != 3;
  int hits = 0, bodies = 0;
  std::vector<int> seen(model.m->nbody, 0);
  for (int i = 0; i < 120; ++i) {
    for (int j = 0; j < 120; ++j) {
      const Eigen::Vector3d target(-0.45 + 0.9 * i / 119.0, -0.45 + 0.9 * j / 119.0, 0.0);
      const Eigen::Vector3d dir = (target - eye).normalized();
      int geom = -1;
      const double t = mj_ray(model.m, model.d, eye.data(), dir.data(), groups, 1, -1, &geom);
      sp::RayHit hit;
      const bool found = caster.Cast(eye, dir, 10.0, &hit);
      ASSERT_EQ(found, geom >= 0) << i << " " << j;
      if (!found) continue;
      sp::RayHit b;
      ASSERT_TRUE(binned.Cast(eye, dir, 10.0, &b));
      EXPECT_EQ(b.distance_m, hit.distance_m);
      EXPECT_EQ(b.body, hit.body);
      ++hits;
      EXPECT_NEAR(hit.distance_m, t, 1e-6) << i << " " << j << " geom " << geom;
      bodies += hit.body == model.m->geom_bodyid[geom];
      ++seen[hit.body];
    }
  }
  EXPECT_EQ(hits, 120 * 120) << "the floor is under every ray";
  EXPECT_EQ(bodies, hits);
  for (int b = 0; b < model.m->nbody; ++b) {
    const std::string name = mj_id2name(model.m, mjOBJ_BODY, b);
    if (name == "ghosts") {
      EXPECT_EQ(seen[b], 0) << name;
    } else {
      EXPECT_GT(seen[b], 20) << name << " is in the fan";
    }
  }
}

// Tests that the snapshot is the state at Update(): after the bodies move, an old
// snapshot still shows them where they were, a new one where they are.
TEST(MujocoSnapshotCasterTest, ShowsTheStateOfItsLastUpdate) {
  Model model(kPrimitives);
  ASSERT_NE(model.m, nullptr);
  MujocoSnapshotCaster before, after;
  before.Update(model.m, model.d);
  const int body = mj_name2id(model.m, mjOBJ_BODY, "b_sphere");
  model.m->body_pos[3 * body] += 0.2;
  mj_forward(model.m, model.d);
  after.Update(model.m, model.d);
  const Eigen::Vector3d eye(0.0, -0.3, 1.0), down(0, 0, -1);
  sp::RayHit a, b;
  ASSERT_TRUE(before.Cast(eye, down, 10.0, &a));
  ASSERT_TRUE(after.Cast(eye, down, 10.0, &b));
  EXPECT_EQ(a.body, body);
  EXPECT_NEAR(a.distance_m, 1.0 - 0.05 - 0.06, 1e-9);
  EXPECT_EQ(b.body, 0) << "the floor, where the sphere was";
  EXPECT_NEAR(b.distance_m, 1.2, 1e-9);
}

// Tests the direction bins in every direction, from a viewpoint inside a body's bounding
// sphere (the "ghosts", whose box spans the model) and from outside all of them: each
// ray of a sphere of directions hits what the unbinned caster hits.
TEST(MujocoSnapshotCasterTest, DirectionBinsMissNothingInAnyDirection) {
  Model model(kPrimitives);
  ASSERT_NE(model.m, nullptr);
  MujocoSnapshotCaster all;
  all.Update(model.m, model.d);
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(0.05, 0.1, 0.3), Eigen::Vector3d(0, 0, 0.1),
                                     Eigen::Vector3d(-2.0, 0.5, 0.4)}) {
    MujocoSnapshotCaster binned;
    binned.Update(model.m, model.d, eye);
    int hits = 0;
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 400; ++j) {
        const double el = M_PI * (i + 0.5) / 200 - M_PI / 2, az = 2 * M_PI * j / 400;
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
        sp::RayHit a, b;
        const bool ha = all.Cast(eye, dir, 10.0, &a);
        ASSERT_EQ(binned.Cast(eye, dir, 10.0, &b), ha) << eye.transpose() << " " << i << " " << j;
        if (!ha) continue;
        ++hits;
        EXPECT_EQ(a.distance_m, b.distance_m);
        EXPECT_EQ(a.body, b.body);
      }
    }
    EXPECT_GT(hits, 1000) << eye.transpose();
  }
}

struct Frame {
  std::vector<float> z;
  double ms = 0;
};

Frame Render(sp::DepthCamera* camera, const sp::RayCaster& caster) {
  const auto t0 = std::chrono::steady_clock::now();
  const sp::OrganizedCloud c = camera->Render(caster, sp::ThesisCameraPose());
  Frame f;
  f.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  f.z.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) f.z[i] = c.xyz_m[3 * i + 2];
  return f;
}

// Tests the snapshot on the cell as the plugin renders it (thesis catalog, three
// objects, the arm at q_home, the thesis camera, no noise): pixel by pixel against the
// mj_ray caster World::caster(). A pixel differs when one has a return and the other
// not, or the depths differ by more than 1 mm.
TEST(MujocoSnapshotCasterTest, DepthFrameOfTheCellMatchesWorldCaster) {
  WorldSpec spec;
  spec.catalog = sp::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  spec.scene = sp::Scene::Load(SSG_THREE_OBJECTS, spec.catalog);
  spec.q_initial_rad = kHome;
  World world(spec);
  world.Step(50);
  // As the plugin takes it: the camera's origin as the viewpoint.
  MujocoSnapshotCaster snapshot;
  snapshot.Update(world.raw_model(), world.raw_data(), sp::ThesisCameraPose().translation());
  EXPECT_EQ(snapshot.num_skipped(), 0u);

  sp::TofNoiseModel noise;
  noise.enabled = false;
  sp::DepthCamera camera(sp::CameraIntrinsics{}, noise, 1);
  const Frame ours = Render(&camera, snapshot);
  const Frame mj = Render(&camera, world.caster());
  ASSERT_EQ(ours.z.size(), mj.z.size());
  size_t valid = 0, differ = 0;
  double worst_m = 0;
  for (size_t i = 0; i < ours.z.size(); ++i) {
    const bool a = !std::isnan(ours.z[i]), b = !std::isnan(mj.z[i]);
    valid += b;
    if (a != b) {
      ++differ;
    } else if (a) {
      const double dz = std::abs(ours.z[i] - mj.z[i]);
      worst_m = std::max(worst_m, dz);
      differ += dz > 1e-3;
    }
  }
  const double share = static_cast<double>(differ) / ours.z.size();
  std::printf(
      "cell, 512 x 424, %zu shapes: %zu valid pixels (mj_ray); %zu differ > 1 mm "
      "(%.4f %%), largest agreeing difference %.2g m; one frame: snapshot %.1f ms, "
      "mj_ray %.1f ms\n",
      snapshot.num_shapes(), valid, differ, 100 * share, worst_m, ours.ms, mj.ms);
  RecordProperty("pixels_differing", static_cast<int>(differ));
  EXPECT_GT(valid, 0.4 * ours.z.size());
  // Every geom of the cell is a primitive the analytic caster has in closed form.
  EXPECT_LE(share, 1e-4);
}

// Tests that the snapshot sees the arm and the hand where World::caster() does after a
// move (the body hit, pixel by pixel), not only the static table and objects.
TEST(MujocoSnapshotCasterTest, BodiesHitMatchWorldCasterAfterAMove) {
  WorldSpec spec;
  spec.catalog = sp::ObjectCatalog::Load(SSG_THESIS_OBJECTS);
  spec.scene = sp::Scene::Load(SSG_THREE_OBJECTS, spec.catalog);
  spec.q_initial_rad = kHome;
  World world(spec);
  arm::JointVector q = kHome;
  q[0] = 0.4;
  q[3] = -1.3;
  world.CommandJoints(q, arm::JointVector::Zero());
  world.Step(400);
  const Eigen::Isometry3d X = sp::ThesisCameraPose();
  MujocoSnapshotCaster snapshot;
  snapshot.Update(world.raw_model(), world.raw_data(), X.translation());
  const sp::CameraIntrinsics k;
  int hits = 0, same_body = 0, robot = 0, mismatched = 0;
  double worst_m = 0;
  for (uint32_t v = 0; v < k.height; v += 2) {
    for (uint32_t u = 0; u < k.width; u += 2) {
      const Eigen::Vector3d dir =
          X.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      sp::RayHit a, b;
      const bool ha = snapshot.Cast(X.translation(), dir, 9.0, &a);
      const bool hb = world.caster().Cast(X.translation(), dir, 9.0, &b);
      mismatched += ha != hb;
      if (!ha || !hb) continue;
      ++hits;
      worst_m = std::max(worst_m, std::abs(a.distance_m - b.distance_m));
      same_body += a.body == b.body;
      const std::string name = mj_id2name(world.raw_model(), mjOBJ_BODY, b.body);
      robot += name != "world" && name.rfind("object_", 0) != 0;
    }
  }
  std::printf(
      "after a move: %d rays hit (%d on the robot), %d hit one caster only, %d another "
      "body, largest distance difference %.2g m\n",
      hits, robot, mismatched, hits - same_body, worst_m);
  EXPECT_GT(robot, 500) << "the arm and the hand are in view";
  EXPECT_GE(same_body, hits - hits / 1000);
  EXPECT_LE(mismatched, hits / 10000);
  EXPECT_LT(worst_m, 1e-6);
}

}  // namespace
}  // namespace ssg::sim
