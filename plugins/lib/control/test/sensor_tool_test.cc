#include "ssg/control/sensor_tool.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ssg::control {
namespace {

// Tests the tool below the shipped URDF's F/T sensor against the URDF's numbers summed
// by hand: the adapter (0.12 kg, CoM 33.3 + 7.5 mm down the flange axis) and the
// gripper (0.6 kg; its {H} frame is R_x(pi/2) at (-32, 52.5, 100) mm from the adapter,
// its CoM (32, -42.5, 52.5) mm in {H}, which is (0, 0, 57.5) mm from the adapter).
TEST(SensorToolTest, ShippedUrdfToolIsAdapterPlusGripper) {
  const SensorTool t = ReadSensorToolFile(SSG_CONTROL_TEST_URDF, "iiwa_link_ee", "ft_sensor");
  EXPECT_TRUE(t.X_flange_sensor.isApprox(Eigen::Isometry3d::Identity()));
  ASSERT_EQ(t.links, (std::vector<std::string>{"ssg_adapter", "ssg_hand"}));
  EXPECT_NEAR(t.tool.mass_kg, 0.72, 1e-12);
  const double z_adapter = 0.0333 + 0.0075, z_hand = 0.0333 + 0.0575;
  const double z = (0.12 * z_adapter + 0.6 * z_hand) / 0.72;
  EXPECT_NEAR(t.tool.p_S_com_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(t.tool.p_S_com_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(t.tool.p_S_com_m.z(), z, 1e-12);
  // The hand's box inertia turned by R_x(pi/2): Iyy and Izz swap.
  const double da = z_adapter - z, dh = z_hand - z;
  const double shift = 0.12 * da * da + 0.6 * dh * dh;
  const Eigen::Matrix3d& I = t.tool.I_com_S_kgm2;
  EXPECT_NEAR(I(0, 0), 0.000044 + 0.000913 + shift, 1e-12);
  EXPECT_NEAR(I(1, 1), 0.000044 + 0.001206 + shift, 1e-12);
  EXPECT_NEAR(I(2, 2), 0.000084 + 0.001396, 1e-12);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(I(1, 2), 0.0, 1e-12);
}

TEST(SensorToolTest, MissingSensorLinkIsAClearError) {
  try {
    ReadSensorToolFile(SSG_CONTROL_TEST_URDF, "iiwa_link_ee", "ati_gamma");
    FAIL() << "found a link that is not there";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no link 'ati_gamma' rigidly attached below"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadSensorToolFile("/nonexistent.urdf", "iiwa_link_ee", "ft_sensor"),
               std::invalid_argument);
}

}  // namespace
}  // namespace ssg::control
