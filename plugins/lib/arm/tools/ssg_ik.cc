// ssg ik --pose x,y,z,qx,qy,qz,qw [--frame hand|flange] [--seed-joints ...] [--json]
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_util.h"
#include "ssg/arm/inverse_kinematics.h"
#include "ssg/arm/scene.h"

int main(int argc, char** argv) {
  CLI::App app{"Inverse kinematics (damped least squares, null space, restarts)"};
  std::string pose, frame = "hand", seed_joints;
  bool json = false;
  int random_seeds = 12;
  app.add_option("--pose", pose, "x,y,z [m], qx,qy,qz,qw (unit quaternion) in {base}")->required();
  app.add_option("--frame", frame, "the frame to place: hand ({H}) or flange")
      ->check(CLI::IsMember({"hand", "flange"}));
  app.add_option("--seed-joints", seed_joints, "q1,...,q7 [rad] first seed (default q_home)");
  app.add_option("--random-seeds", random_seeds, "random restarts after the first seed")
      ->check(CLI::Range(0, 1000));
  app.add_flag("--json", json, "JSON on stdout");
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace ssg::arm;
    const RobotModel model = RobotModel::LoadDefault();
    const auto v = cli::ParseNumbers(pose, 7, "--pose", "x,y,z,qx,qy,qz,qw");
    const Eigen::Quaterniond quat(v[6], v[3], v[4], v[5]);
    if (std::abs(quat.norm() - 1.0) > 1e-3)
      throw ArmError("--pose: the quaternion's norm is " + std::to_string(quat.norm()) +
                     ", expected a unit quaternion");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = quat.normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    JointVector seed = HomePosition();
    if (!seed_joints.empty())
      seed = model.ToJointVector(
          cli::ParseNumbers(seed_joints, kNumJoints, "--seed-joints", "q1,...,q7 in rad"),
          "--seed-joints");
    const InverseKinematics ik(model, frame == "hand" ? model.X_7_hand() : model.X_7_flange());
    IkOptions o;
    o.random_seeds = random_seeds;
    const IkResult r = ik.Solve(X, {seed}, o);
    if (json) {
      nlohmann::json j{{"success", r.success},
                       {"joints_rad", cli::VectorJson(r.q)},
                       {"iterations", r.iterations},
                       {"seeds_tried", r.seeds_tried},
                       {"position_error_m", r.position_error_m},
                       {"orientation_error_rad", r.orientation_error_rad}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << (r.success ? "solved" : "NOT solved") << ": q = " << cli::VectorText(r.q)
                << " rad\n"
                << r.iterations << " iterations over " << r.seeds_tried << " seed(s), residual "
                << r.position_error_m << " m, " << r.orientation_error_rad << " rad\n";
    }
    if (!r.success) std::cerr << "ssg ik: no solution within the joint limits\n";
    return r.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ssg ik: " << e.what() << "\n";
    return 2;
  }
}
