#include "ssg/perception/depth_camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ssg::perception {
namespace {

// A wall facing the camera at distance `z_m`.
AnalyticRayCaster Wall(double z_m) {
  AnalyticRayCaster c;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, z_m + 0.05);
  c.AddBody(Shape::kBox, {20, 20, 0.1}, X);
  return c;
}

// Mean and standard deviation of z over the central 100 x 100 pixels.
std::pair<double, double> CentreStats(const OrganizedCloud& c) {
  double s = 0, s2 = 0;
  int n = 0;
  for (uint32_t v = 162; v < 262; ++v) {
    for (uint32_t u = 206; u < 306; ++u) {
      const float z = c.xyz_m[3 * (v * c.width + u) + 2];
      if (std::isnan(z)) continue;
      s += z;
      s2 += z * z;
      ++n;
    }
  }
  const double m = s / n;
  return {m, std::sqrt(s2 / n - m * m)};
}

TEST(DepthCameraTest, FrameIsOrganizedKinectSizeAndUnbiased) {
  DepthCamera cam(CameraIntrinsics{}, TofNoiseModel{}, 1);
  const OrganizedCloud c = cam.Render(Wall(1.0), Eigen::Isometry3d::Identity());
  EXPECT_EQ(c.width, 512u);
  EXPECT_EQ(c.height, 424u);
  EXPECT_EQ(c.xyz_m.size(), 3u * 512 * 424);
  auto [mean, sigma] = CentreStats(c);
  EXPECT_NEAR(mean, 1.0, 5e-4);
  EXPECT_NEAR(sigma, TofAxialSigma(TofNoiseModel{}, 1.0, 0.0), 3e-4);
}

TEST(DepthCameraTest, NoiseGrowsWithDistanceAndIncidence) {
  const TofNoiseModel m;
  EXPECT_LT(TofAxialSigma(m, 1.0, 0), TofAxialSigma(m, 3.0, 0));
  EXPECT_LT(TofAxialSigma(m, 1.0, 0), TofAxialSigma(m, 1.0, 1.2));
  DepthCamera cam(CameraIntrinsics{}, m, 2);
  const double near = CentreStats(cam.Render(Wall(1.0), Eigen::Isometry3d::Identity())).second;
  const double far = CentreStats(cam.Render(Wall(3.0), Eigen::Isometry3d::Identity())).second;
  EXPECT_GT(far, 1.5 * near);
}

TEST(DepthCameraTest, SameSeedSameFrameOtherSeedOtherFrame) {
  DepthCamera a(CameraIntrinsics{}, TofNoiseModel{}, 7), b(CameraIntrinsics{}, TofNoiseModel{}, 7),
      c(CameraIntrinsics{}, TofNoiseModel{}, 8);
  const auto wall = Wall(1.5);
  const OrganizedCloud fa = a.Render(wall, Eigen::Isometry3d::Identity());
  const OrganizedCloud fb = b.Render(wall, Eigen::Isometry3d::Identity());
  const OrganizedCloud fc = c.Render(wall, Eigen::Isometry3d::Identity());
  EXPECT_EQ(0, std::memcmp(fa.xyz_m.data(), fb.xyz_m.data(), fa.xyz_m.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(fa.xyz_m.data(), fc.xyz_m.data(), fa.xyz_m.size() * sizeof(float)));
}

TEST(DepthCameraTest, OutOfRangeIsNaN) {
  DepthCamera cam(CameraIntrinsics{}, TofNoiseModel{}, 1);
  for (double z : {0.3, 5.0}) {
    const OrganizedCloud c = cam.Render(Wall(z), Eigen::Isometry3d::Identity());
    size_t valid = 0;
    for (size_t i = 0; i < c.size(); ++i) valid += !std::isnan(c.xyz_m[3 * i + 2]);
    EXPECT_EQ(valid, 0u) << z;
  }
}

// Tests the ToF artefacts: a surface seen at grazing incidence loses returns, and a
// depth edge produces flying pixels between the two surfaces.
TEST(DepthCameraTest, GrazingSurfacesLoseReturnsAndEdgesFly) {
  AnalyticRayCaster c;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // A floor 0.3 m below a camera looking forward: incidence grows towards the horizon.
  X.translation() = Eigen::Vector3d(0, 0.35, 2);
  c.AddBody(Shape::kBox, {4, 0.1, 4}, X);
  // A box in front, 1 m away, with a far wall behind it at 2 m.
  Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
  B.translation() = Eigen::Vector3d(0, -0.2, 1.0);
  c.AddBody(Shape::kBox, {0.3, 0.3, 0.1}, B);
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.translation() = Eigen::Vector3d(0, 0, 2.05);
  c.AddBody(Shape::kBox, {4, 0.6, 0.1}, W);
  TofNoiseModel ideal;
  ideal.enabled = false;
  DepthCamera clean(CameraIntrinsics{}, ideal, 1), noisy(CameraIntrinsics{}, TofNoiseModel{}, 1);
  const OrganizedCloud a = clean.Render(c, Eigen::Isometry3d::Identity());
  const OrganizedCloud b = noisy.Render(c, Eigen::Isometry3d::Identity());
  size_t valid_a = 0, valid_b = 0, flying = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    valid_a += !std::isnan(a.xyz_m[3 * i + 2]);
    valid_b += !std::isnan(b.xyz_m[3 * i + 2]);
    const float z = b.xyz_m[3 * i + 2];
    if (z > 1.1f && z < 1.9f) ++flying;
  }
  EXPECT_GT(valid_a, valid_b + 100);  // grazing floor pixels dropped
  EXPECT_GT(flying, 50u);             // between the box (1 m) and the wall (2 m)
}

}  // namespace
}  // namespace ssg::perception
