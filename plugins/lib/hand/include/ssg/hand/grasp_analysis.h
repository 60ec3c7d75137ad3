#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ssg/hand/grasp_matrix.h"
#include "ssg/hand/hand_model.h"

namespace ssg::hand {

/// A solid object in {H}: a sphere, an upright cylinder (axis z) or an axis-aligned box.
struct Shape {
  enum class Kind { kSphere, kCylinder, kBox };
  Kind kind = Kind::kBox;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;                                ///< sphere, cylinder
  double height_m = 0.0;                                ///< cylinder
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();  ///< box: full sides along x, y, z

  static Shape Sphere(const Eigen::Vector3d& centre_m, double radius_m);
  static Shape Cylinder(const Eigen::Vector3d& centre_m, double radius_m, double height_m);
  static Shape Box(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& extents_m);

  /// [m] signed distance to the surface (negative inside).
  double SignedDistance(const Eigen::Vector3d& p) const;
  /// Outward unit normal at (near) p: the distance gradient.
  Eigen::Vector3d OutwardNormal(const Eigen::Vector3d& p) const;
  /// [m] lowest z and the y interval of the object.
  double MinZ() const;
  Eigen::Vector2d YRange() const;
};

/// What one finger did when the hand closed on an object.
struct FingerContact {
  bool collides_when_open = false;  ///< the open finger already intersects the object
  bool touched = false;             ///< the finger met the object before full closure
  double progress = 1.0;            ///< bend progress where it stopped
  Contact contact;
};

/// The hand closed on an object: each finger bends until it meets it (the differential
/// lets the other go on), the object rests on the scoop.
struct GraspOnObject {
  FingerContact left;
  FingerContact right;
  std::vector<Contact> contacts;  ///< finger contacts, then the scoop support
  /// Both fingers reach the object from an open pose that does not intersect it.
  bool feasible = false;
  double gii = 0.0;  ///< hard-finger GII about the object centre
};

/// Bends one finger at dovetail angle theta until it meets `object`.
FingerContact CloseFingerOn(const HandModel& model, Side side, double theta_rad,
                            const Shape& object);

/// Closes the model on `object` with `setting`.
GraspOnObject CloseOnObject(const HandModel& model, const FingerSetting& setting,
                            const Shape& object);

/// One row of Table 3.2: the thesis's value and ours.
struct GiiRow {
  std::string object;
  FingerSetting setting;
  std::string setting_text;  ///< "3π/4, -π/4"
  double gii = 0.0;
  double thesis_gii = 0.0;
  bool feasible = false;
};

/// The 12 settings of Table 3.2 on the sphere (r 35 mm), the upright cylinder (h 160,
/// r 20 mm) and the upright cuboid (30 × 150 × 130 mm), centred between the fingers,
/// centred on the scoop where they fit on it and against the palm otherwise.
std::vector<GiiRow> ReproduceTable32(const HandModel& model);

}  // namespace ssg::hand
