// ssg fk --joints q1,...,q7 [--json]: flange and gripper frame {H} in {base}.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_util.h"
#include "ssg/arm/robot_model.h"

int main(int argc, char** argv) {
  CLI::App app{"Forward kinematics of the iiwa 7 R800 with the Soft ScoopGripper"};
  std::string joints;
  bool json = false;
  app.add_option("--joints", joints, "q1,...,q7 [rad]")->required();
  app.add_flag("--json", json, "JSON on stdout");
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace ssg::arm;
    const RobotModel model = RobotModel::LoadDefault();
    const JointVector q = model.ToJointVector(
        cli::ParseNumbers(joints, kNumJoints, "--joints", "q1,...,q7 in rad"), "--joints");
    const Eigen::Isometry3d F = model.CalcFlangePose(q);
    const Eigen::Isometry3d H = model.CalcHandPose(q);
    if (json) {
      nlohmann::json j{{"joints_rad", cli::VectorJson(q)},
                       {"flange", cli::PoseJson(F)},
                       {"hand", cli::PoseJson(H)}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "flange: " << cli::PoseText(F) << "\n"
                << "hand {H}: " << cli::PoseText(H) << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ssg fk: " << e.what() << "\n";
    return 2;
  }
}
