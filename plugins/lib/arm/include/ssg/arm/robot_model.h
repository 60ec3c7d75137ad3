#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace ssg::arm {

inline constexpr int kNumJoints = 7;
/// Moving bodies of the chain: the base (0) and links 1..7; everything rigidly attached
/// to link 7 (flange, F/T sensor, adapter, gripper) belongs to body 7.
inline constexpr int kNumBodies = kNumJoints + 1;

using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
/// Geometric Jacobian, rows [ω; v] (Drake's spatial velocity order), in {base}.
using Jacobian = Eigen::Matrix<double, 6, kNumJoints>;
using BodyPoses = std::array<Eigen::Isometry3d, kNumBodies>;

/// A collision primitive in its body's frame. Cylinders and capsules lie along the local
/// z axis and are centred on the frame origin (FCL's convention).
struct Shape {
  enum class Type { kBox, kSphere, kCylinder, kCapsule };
  Type type = Type::kBox;
  /// Box: side lengths x, y, z [m]. Sphere: (radius, 0, 0). Cylinder and capsule:
  /// (radius, length, 0), length between the end caps' centres for a capsule.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_body_shape = Eigen::Isometry3d::Identity();
  std::string name;  ///< for diagnostics: "iiwa_link_4", "gripper_wrist"
};

/// One revolute joint of the chain, as in the URDF.
struct JointInfo {
  std::string name;
  /// Joint frame in the parent body's frame at q = 0.
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
  double lower_rad = 0;
  double upper_rad = 0;
  double velocity_radps = 0;
  double effort_nm = 0;
};

/// One URDF link merged into a body (the body's own link first, then the links rigidly
/// attached to it, in tree order), with its mass properties as the URDF gives them.
struct LinkInfo {
  std::string name;
  Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
  double mass_kg = 0;                                         ///< 0 for a frame-only link
  Eigen::Vector3d p_link_com_m = Eigen::Vector3d::Zero();     ///< [m] CoM in the link frame
  Eigen::Matrix3d I_com_link_kgm2 = Eigen::Matrix3d::Zero();  ///< [kg*m^2] about the CoM, link axes
};

struct BodyInfo {
  std::string name;
  std::vector<Shape> shapes;
  double mass_kg = 0;  ///< including rigidly attached links
  /// The URDF links of this body (the simulator needs them apart: the F/T sensor splits
  /// body 7 into the arm's side and the tool's side).
  std::vector<LinkInfo> links;
};

/// The 7-DOF arm read from a URDF: joints, limits, bodies with their collision shapes,
/// forward kinematics and the geometric Jacobian of the tool frame {H}. Kinematics is
/// an Eigen product of the joint transforms (no KDL): FK of the hand takes ~0.4 µs.
class RobotModel {
 public:
  /// Parses the URDF at `path` (urdfdom). Throws ArmError naming the file and what is
  /// missing: the 7 revolute joints from `iiwa_link_0`, the `iiwa_link_ee` flange and
  /// the `ssg_hand` frame.
  static RobotModel FromUrdfFile(const std::string& path);
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source_name);

  /// The installed or in-tree iiwa7_ssg.urdf: $SSG_ARM_URDF if set, else
  /// <exe>/../share/ssg/urdf, else the source tree's copy. Throws ArmError listing
  /// where it looked.
  static std::string DefaultUrdfPath();
  /// FromUrdfFile(DefaultUrdfPath()).
  static RobotModel LoadDefault();

  const std::array<JointInfo, kNumJoints>& joints() const { return joints_; }
  const std::array<BodyInfo, kNumBodies>& bodies() const { return bodies_; }
  JointVector lower_limits() const;
  JointVector upper_limits() const;
  JointVector velocity_limits() const;
  /// Flange and {H} in body 7's frame.
  const Eigen::Isometry3d& X_7_flange() const { return X_7_flange_; }
  const Eigen::Isometry3d& X_7_hand() const { return X_7_hand_; }
  double total_mass_kg() const;
  const std::string& source() const { return source_; }

  /// Throws ArmError if a value is not finite or outside the joint limits (+ `tolerance`);
  /// `what` names the input in the message ("--joints", "start").
  void ValidateJoints(const JointVector& q, const std::string& what,
                      double tolerance_rad = 1e-9) const;
  /// Same for a std::vector: also refuses a count other than 7.
  JointVector ToJointVector(const std::vector<double>& q, const std::string& what) const;

  /// Poses of the bodies in {base}.
  void CalcBodyPoses(const JointVector& q, BodyPoses* X_base_body) const;
  Eigen::Isometry3d CalcHandPose(const JointVector& q) const;
  Eigen::Isometry3d CalcFlangePose(const JointVector& q) const;
  /// Geometric Jacobian of the frame X_7_tool (e.g. X_7_hand()): rows [ω; v] in {base},
  /// v of the tool frame's origin.
  Jacobian CalcJacobian(const JointVector& q, const Eigen::Isometry3d& X_7_tool) const;

  /// Attaches extra shapes (in body 7's frame) to body 7, e.g. the gripper.
  void AddShapesToBody7(const std::vector<Shape>& shapes);

 private:
  RobotModel() = default;
  std::array<JointInfo, kNumJoints> joints_;
  std::array<BodyInfo, kNumBodies> bodies_;
  Eigen::Isometry3d X_7_flange_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_7_hand_ = Eigen::Isometry3d::Identity();
  std::string source_;
};

}  // namespace ssg::arm
