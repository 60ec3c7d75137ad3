#pragma once

// What the world and its MJCF share: the names of the model's elements and the numbers
// derived from the project's models (private to ssg::sim).

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "ssg/arm/robot_model.h"
#include "ssg/hand/hand_model.h"
#include "ssg/sim/world.h"

namespace ssg::sim::internal {

namespace names {
inline constexpr const char* kTable = "table";         // the box, seen
inline constexpr const char* kTableTop = "table_top";  // its top plane, touched
inline constexpr const char* kTool = "ssg_tool";       // below the F/T sensor: adapter + gripper
inline constexpr const char* kHand = "ssg_hand";       // {H}, the wrist
inline constexpr const char* kFtSite = "ft_sensor";
inline constexpr const char* kFtForce = "ft_force";
inline constexpr const char* kFtTorque = "ft_torque";
inline constexpr const char* kScoop = "scoop";
inline constexpr const char* kScoopBevel = "scoop_bevel";  // the mesh and its geom
inline constexpr const char* kScoopHinge = "scoop_hinge";
inline constexpr const char* kScoopHeave = "scoop_heave";  // the flexure's give along {H} z
inline constexpr const char* kFingerTendon = "finger_tendon";
inline constexpr const char* kScoopTendon = "scoop_tendon";
inline constexpr const char* kFingerMotor = "finger_motor";
inline constexpr const char* kScoopMotor = "scoop_motor";
inline constexpr const char* kFingerShaft = "finger_motor_shaft";  // slide joints
inline constexpr const char* kScoopShaft = "scoop_motor_shaft";
}  // namespace names

/// "finger_left" / "finger_right": the dovetail body (first phalanx); phalanx k (2..n) is
/// FingerBody(side, k), hinge k (1..n-1) FingerHinge(side, k).
std::string FingerBody(hand::Side side, int phalanx);
std::string FingerHinge(hand::Side side, int hinge);
std::string ArmActuator(int joint);  // "arm_1".."arm_7"
std::string ObjectBody(int index);   // "object_0"...

/// Geom group of collision-only geoms (the table's plane): not rendered, not ray-cast.
inline constexpr int kCollisionOnlyGroup = 3;

/// [m] how far the scoop's flexure gives along {H} z before a hard stop.
inline constexpr double kScoopHeaveRangeM = 0.003;

/// [kg] each motor shaft's body (its inertia is the joint's armature).
inline constexpr double kShaftMassKg = 0.001;
/// [rad] how far the shafts may turn past their range before a hard stop.
inline constexpr double kShaftBacklashRad = 0.5;

/// [rad/m] shaft angle per metre of its slide joint: the slide pays in one metre of
/// rope per branch, the pulley winds r per radian (the finger tendon has two branches
/// in series through the differential).
double ShaftRatio(const ServoSpec& servo, int branches);

/// Masses of the SSG's parts [kg]; the wrist takes what the URDF's gripper mass leaves.
struct HandMasses {
  double rigid_kg = 0;  // one phalanx
  double flex_kg = 0;   // one flexible module
  double scoop_kg = 0;
  double wrist_kg = 0;
  double total_kg = 0;
};
HandMasses ComputeHandMasses(const hand::HandGeometry& g, const HandPhysics& p,
                             double gripper_mass_kg);

/// Mass properties of the scoop (the plate and its bevelled edge, rigid density) in the
/// scoop body's frame ({H} at the hinge angle 0).
struct ScoopInertia {
  double mass_kg = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();
};
ScoopInertia ComputeScoopInertia(const hand::HandGeometry& g, const HandPhysics& p);

/// Rotation of a finger's dovetail body in {H} at dovetail angle theta: about the
/// dovetail axis -y, so that the body's -z is HandModel::BendDirection(theta).
Eigen::Quaterniond FingerBaseRotation(double theta_rad);

/// Spring rest angles of a finger's hinges (base to tip) at dovetail angle theta: the
/// pre-tilt that keeps the unloaded finger straight with {H} z up (zeros without it).
std::vector<double> FingerSpringRefs(const hand::HandGeometry& g, const HandPhysics& p,
                                     double theta_rad);
/// Spring rest angle of the scoop hinge that puts its rest, under gravity with {H} z up,
/// at HandPhysics::scoop_rest_rad.
double ScoopSpringRef(const hand::HandGeometry& g, const HandPhysics& p);

/// Points of the hand in their bodies' frames (for the reference points of section 3.2).
Eigen::Vector3d FingerTipInBody(const hand::HandGeometry& g);      // on FingerBody(side, n)
Eigen::Vector3d FingerPhalanxInBody(const hand::HandGeometry& g);  // centre of phalanx n
Eigen::Vector3d ScoopEdgeInBody(const hand::HandGeometry& g);      // on the scoop body

/// Catalog names of the scene's objects: "name", or "name#k" (k = 1, 2...) for every
/// copy of an object the scene places more than once. Throws SimError for an object
/// that is not in the catalog.
std::vector<std::string> ObjectNames(const WorldSpec& spec);

/// Validates the spec (finite, positive, in range), throwing SimError naming the field.
void ValidateSpec(const WorldSpec& spec, const arm::RobotModel& robot);

/// The MJCF of `spec` with the arm `robot`.
std::string BuildMjcf(const WorldSpec& spec, const arm::RobotModel& robot);

/// Compiles MJCF text (MuJoCo's in-memory file system); throws SimError with MuJoCo's
/// message. The caller owns the model (mj_deleteModel).
::mjModel_* CompileMjcf(const std::string& xml);

/// The robot of spec.urdf_path (or the default URDF); throws SimError.
arm::RobotModel LoadRobot(const WorldSpec& spec);

/// The URDF link `name` of body 7, or throws SimError.
const arm::LinkInfo& Body7Link(const arm::RobotModel& robot, const std::string& name);

}  // namespace ssg::sim::internal
