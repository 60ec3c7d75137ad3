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
  std::vector<Contact> contacts;  ///< left finger's, right finger's, then scoop and palm
  int left_contacts = 0;          ///< contacts of the left finger (phalanxes)
  int right_contacts = 0;
  int support_contacts = 0;       ///< scoop and palm
  /// Both fingers reach the object from an open pose that does not intersect it.
  bool feasible = false;
  double gii = 0.0;  ///< GII about the object centre (ContactOptions)
};

/// Bends one finger at dovetail angle theta, all flexible modules equally (the free
/// closing motion), until it first meets `object`. Fast: the selectors use it to check
/// that a finger reaches the object.
FingerContact CloseFingerOn(const HandModel& model, Side side, double theta_rad,
                            const Shape& object);

/// One finger wrapped on an object: the quasi-static rest pose under the stall tension.
struct FingerWrap {
  bool collides_when_open = false;
  bool touched = false;
  std::vector<double> bends_rad;  ///< per flexible module, base to tip
  std::vector<Contact> contacts;  ///< one per rigid phalanx pressing on the object
  std::vector<int> phalanges;     ///< index (0 = proximal) of each contact's phalanx
};

/// The finger at dovetail angle theta closed on `object` by the tendon: each flexible
/// module is an elastic hinge of equal stiffness driven by the same tendon tension, so
/// in free space all bend to flex_max_bend_rad (the free closing motion); against the
/// object the rest pose minimises the elastic energy Σ (β_j - β_max)² subject to no
/// rigid phalanx entering the object or the scoop/table plane (penalty, Ceres). The
/// modules past a blocked phalanx keep bending, so the finger wraps and touches with
/// every phalanx that reaches the object (thesis section 3: soft fingers adapt).
FingerWrap WrapFingerOn(const HandModel& model, Side side, double theta_rad,
                        const Shape& object);

/// What the grasp matrix of Table 3.2 is built from.
struct ContactOptions {
  /// Contacts on every phalanx the wrapped finger presses (WrapFingerOn); false: one
  /// contact per finger where it first meets the object (CloseFingerOn).
  bool wrap_fingers = true;
  /// The object's footprint on the scoop and its face against the palm as contacts
  /// (the vertices of each contact patch, as SynGrasp would place point contacts).
  bool scoop_contacts = true;
  bool palm_contacts = true;
  ContactModel contact_model = ContactModel::kHardFinger;
  /// [m] length unit of the grasp matrix's moment rows. The GII is not unit-invariant
  /// (σ_min/σ_max mixes N and N·unit); the thesis computed it in SynGrasp, whose hand
  /// models are in millimetres, and its magnitudes are those of millimetres (docs/hand.md).
  double length_unit_m = 1e-3;
};

/// Closes the model on `object` with `setting`.
GraspOnObject CloseOnObject(const HandModel& model, const FingerSetting& setting,
                            const Shape& object, const ContactOptions& options = {});

/// One row of Table 3.2: the thesis's value and ours.
struct GiiRow {
  std::string object;
  FingerSetting setting;
  std::string setting_text;  ///< "3π/4, -π/4"
  double gii = 0.0;
  double thesis_gii = 0.0;
  bool feasible = false;
  int left_contacts = 0;
  int right_contacts = 0;
  int support_contacts = 0;
};

/// The 12 settings of Table 3.2 on the sphere (r 35 mm), the upright cylinder (h 160,
/// r 20 mm) and the upright cuboid (30 × 150 × 130 mm), centred between the fingers,
/// centred on the scoop where they fit on it and against the palm otherwise.
std::vector<GiiRow> ReproduceTable32(const HandModel& model,
                                     const ContactOptions& options = {});

}  // namespace ssg::hand
