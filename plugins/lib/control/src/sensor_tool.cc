#include "ssg/control/sensor_tool.h"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ssg/arm/urdf_pose.h"

namespace ssg::control {
namespace {

// Depth-first over the fixed joints below `link`: the pose of `target` relative to
// `link`, if it is rigidly attached below it.
bool FindBelow(const urdf::ModelInterface& model, const urdf::Link& link, const std::string& target,
               const Eigen::Isometry3d& X_root_link, Eigen::Isometry3d* X_root_target) {
  if (link.name == target) {
    *X_root_target = X_root_link;
    return true;
  }
  for (const auto& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) continue;
    auto child = model.getLink(j->child_link_name);
    if (child &&
        FindBelow(model, *child, target,
                  X_root_link * arm::UrdfPoseToIsometry(j->parent_to_joint_origin_transform), X_root_target))
      return true;
  }
  return false;
}

struct Part {
  std::string name;
  double mass_kg;
  Eigen::Vector3d com_S_m;
  Eigen::Matrix3d I_com_S_kgm2;
};

void CollectBelow(const urdf::ModelInterface& model, const urdf::Link& link,
                  const Eigen::Isometry3d& X_S_link, const std::string& source,
                  std::vector<Part>* parts) {
  for (const auto& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) {
      throw std::invalid_argument("URDF '" + source + "': joint '" + j->name +
                                  "' below the F/T sensor is not fixed; the wrench "
                                  "compensation needs a rigid tool");
    }
    auto child = model.getLink(j->child_link_name);
    if (!child) continue;
    const Eigen::Isometry3d X_S_child = X_S_link * arm::UrdfPoseToIsometry(j->parent_to_joint_origin_transform);
    if (child->inertial && child->inertial->mass > 0) {
      const urdf::Inertial& in = *child->inertial;
      const Eigen::Isometry3d X_S_com = X_S_child * arm::UrdfPoseToIsometry(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d R = X_S_com.linear();
      parts->push_back({child->name, in.mass, X_S_com.translation(), R * I * R.transpose()});
    } else {
      parts->push_back({child->name, 0.0, X_S_child.translation(), Eigen::Matrix3d::Zero()});
    }
    CollectBelow(model, *child, X_S_child, source, parts);
  }
}

}  // namespace

SensorTool ReadSensorTool(const std::string& urdf_xml, const std::string& source_name,
                          const std::string& flange_link, const std::string& sensor_link) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::invalid_argument("'" + source_name + "' is not a valid URDF");
  auto flange = model->getLink(flange_link);
  if (!flange)
    throw std::invalid_argument("URDF '" + source_name + "' has no flange link '" + flange_link +
                                "'");
  SensorTool out;
  if (!FindBelow(*model, *flange, sensor_link, Eigen::Isometry3d::Identity(),
                 &out.X_flange_sensor)) {
    throw std::invalid_argument("URDF '" + source_name + "': no link '" + sensor_link +
                                "' rigidly attached below '" + flange_link +
                                "' (parameter sensor_link names the F/T sensor's link)");
  }
  std::vector<Part> parts;
  CollectBelow(*model, *model->getLink(sensor_link), Eigen::Isometry3d::Identity(), source_name,
               &parts);
  double m = 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (const Part& p : parts) {
    m += p.mass_kg;
    mc += p.mass_kg * p.com_S_m;
    out.links.push_back(p.name);
  }
  out.tool.mass_kg = m;
  out.tool.p_S_com_m = m > 0 ? Eigen::Vector3d(mc / m) : Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const Part& p : parts) {
    const Eigen::Vector3d d = p.com_S_m - out.tool.p_S_com_m;
    I += p.I_com_S_kgm2 +
         p.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  out.tool.I_com_S_kgm2 = I;
  return out;
}

SensorTool ReadSensorToolFile(const std::string& path, const std::string& flange_link,
                              const std::string& sensor_link) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read the URDF '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ReadSensorTool(ss.str(), path, flange_link, sensor_link);
}

}  // namespace ssg::control
