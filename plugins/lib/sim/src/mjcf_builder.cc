// The MJCF of the cell, generated from the project's models: the arm from its URDF
// (ssg::arm::RobotModel), the SSG from ssg::hand::HandGeometry, the table and the
// objects from the catalog and scene (ssg::perception). docs/sim.md explains every number.
#include "mjcf_builder.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

namespace ssg::sim::internal {
namespace {

constexpr double kGravity = 9.81;
// [m] where the motor shafts' rope ends start, behind the palm face (inside the wrist).
constexpr double kShaftY = -0.04;
constexpr double kGuideY = -0.02;
// [m] height of the scoop tendon's exit on the palm face.
constexpr double kScoopGuideZ = 0.03;

std::string F(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.12g", v);
  return buf;
}
std::string V(const Eigen::Vector3d& v) { return F(v.x()) + " " + F(v.y()) + " " + F(v.z()); }
std::string Q(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond n = q.normalized();
  return F(n.w()) + " " + F(n.x()) + " " + F(n.y()) + " " + F(n.z());
}
std::string Pose(const Eigen::Isometry3d& X) {
  return "pos=\"" + V(X.translation()) + "\" quat=\"" + Q(Eigen::Quaterniond(X.linear())) + "\"";
}
std::string FullInertia(const Eigen::Matrix3d& I) {
  return F(I(0, 0)) + " " + F(I(1, 1)) + " " + F(I(2, 2)) + " " + F(I(0, 1)) + " " + F(I(0, 2)) +
         " " + F(I(1, 2));
}

std::string SideName(hand::Side side) { return side == hand::Side::kLeft ? "left" : "right"; }

Eigen::Matrix3d BoxInertia(double m, const Eigen::Vector3d& size) {
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  return (m / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()))
      .asDiagonal();
}

// Mass properties of several rigid parts in one frame.
struct Inertial {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  // about com
};

Inertial Merge(const std::vector<Inertial>& parts) {
  Inertial out;
  for (const auto& p : parts) {
    out.mass += p.mass;
    out.com += p.mass * p.com;
  }
  if (out.mass <= 0) return out;
  out.com /= out.mass;
  for (const auto& p : parts) {
    const Eigen::Vector3d d = p.com - out.com;
    out.I += p.I + p.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

Inertial LinkInertial(const arm::LinkInfo& l, const Eigen::Isometry3d& X_frame_body) {
  const Eigen::Isometry3d X = X_frame_body * l.X_body_link;
  Inertial in;
  in.mass = l.mass_kg;
  in.com = X * l.p_link_com_m;
  in.I = X.linear() * l.I_com_link_kgm2 * X.linear().transpose();
  return in;
}

std::string InertialXml(const Inertial& in) {
  // MuJoCo refuses a massless body with children that move; every body here has mass.
  return "<inertial pos=\"" + V(in.com) + "\" mass=\"" + F(in.mass) + "\" fullinertia=\"" +
         FullInertia(in.I) + "\"/>";
}

std::string ShapeXml(const arm::Shape& s, const Eigen::Isometry3d& X_frame_body,
                     const std::string& cls) {
  const Eigen::Isometry3d X = X_frame_body * s.X_body_shape;
  std::string type, size;
  switch (s.type) {
    case arm::Shape::Type::kBox:
      type = "box";
      size = V(s.size_m / 2);
      break;
    case arm::Shape::Type::kSphere:
      type = "sphere";
      size = F(s.size_m.x());
      break;
    case arm::Shape::Type::kCylinder:
      type = "cylinder";
      size = F(s.size_m.x()) + " " + F(s.size_m.y() / 2);
      break;
    case arm::Shape::Type::kCapsule:
      type = "capsule";
      size = F(s.size_m.x()) + " " + F(s.size_m.y() / 2);
      break;
  }
  return "<geom class=\"" + cls + "\" name=\"" + s.name + "_" + type + "\" type=\"" + type +
         "\" size=\"" + size + "\" " + Pose(X) + "/>";
}

// Gravity torque on each hinge of a straight, horizontal finger whose bending plane holds
// gravity: sum over the parts beyond the hinge of mass x lever (HandModel's layout).
std::vector<double> StraightFingerGravityTorque(const hand::HandGeometry& g, const HandMasses& m) {
  const int n = g.rigid_modules;
  // Parts along the finger: (position of the CoM from the base [m], mass).
  std::vector<std::pair<double, double>> parts;
  double y = 0;
  for (int k = 0; k < n; ++k) {
    parts.push_back({y + g.rigid_length_m / 2, m.rigid_kg});
    y += g.rigid_length_m;
    if (k + 1 < n) {
      parts.push_back({y + g.flex_length_m / 2, m.flex_kg});
      y += g.flex_length_m;
    }
  }
  std::vector<double> tau(n - 1, 0.0);
  for (int j = 0; j < n - 1; ++j) {
    const double hinge = (j + 1) * g.rigid_length_m + j * g.flex_length_m + g.flex_length_m / 2;
    for (const auto& [p, mass] : parts) {
      // The hinge's own module is split at the hinge: its distal half counts.
      if (std::abs(p - hinge) < 1e-12) {
        tau[j] += 0.5 * mass * kGravity * (g.flex_length_m / 4);
      } else if (p > hinge) {
        tau[j] += mass * kGravity * (p - hinge);
      }
    }
  }
  return tau;
}

std::string Require(bool ok, const std::string& message) {
  if (!ok) throw SimError(message);
  return {};
}

void RequirePositive(const std::string& name, double v, const std::string& unit) {
  if (!std::isfinite(v) || v <= 0) {
    std::ostringstream os;
    os << "world spec: " << name << " = " << v << " " << unit
       << " is not allowed; it must be a finite number > 0";
    throw SimError(os.str());
  }
}

void RequireNonNegative(const std::string& name, double v, const std::string& unit) {
  if (!std::isfinite(v) || v < 0) {
    std::ostringstream os;
    os << "world spec: " << name << " = " << v << " " << unit
       << " is not allowed; it must be a finite number >= 0";
    throw SimError(os.str());
  }
}

void RequireFinite(const std::string& name, double v) {
  if (!std::isfinite(v)) throw SimError("world spec: " + name + " is not a finite number");
}

struct ObjectGeom {
  std::string type;
  std::string size;
  Eigen::Quaterniond q_box_geom = Eigen::Quaterniond::Identity();
  double volume_m3 = 0;  // of the MuJoCo geom as built
};

// The MuJoCo primitive that fills the box `full` with `shape` (docs/formats.md).
// MuJoCo's cylinders and capsules are round: an elliptic cross-section takes the mean
// diameter.
ObjectGeom GeomOf(perception::Shape shape, const Eigen::Vector3d& full, int axis) {
  const Eigen::Vector3d h = full / 2;
  ObjectGeom g;
  switch (shape) {
    case perception::Shape::kBox:
      g.type = "box";
      g.size = V(h);
      g.volume_m3 = full.prod();
      break;
    case perception::Shape::kEllipsoid:
      g.type = "ellipsoid";
      g.size = V(h);
      g.volume_m3 = 4.0 / 3.0 * M_PI * h.prod();
      break;
    case perception::Shape::kSphere:
      g.type = "sphere";
      g.size = F(h.mean());
      g.volume_m3 = 4.0 / 3.0 * M_PI * std::pow(h.mean(), 3);
      break;
    case perception::Shape::kCylinder:
    case perception::Shape::kCapsule: {
      const int a = axis;
      const double r = 0.5 * (h[(a + 1) % 3] + h[(a + 2) % 3]);
      const double half = h[a];
      if (shape == perception::Shape::kCylinder) {
        g.type = "cylinder";
        g.size = F(r) + " " + F(half);
        g.volume_m3 = M_PI * r * r * 2 * half;
      } else {
        g.type = "capsule";
        const double rr = std::min(r, half);
        g.size = F(rr) + " " + F(half - rr);
        g.volume_m3 = M_PI * rr * rr * 2 * (half - rr) + 4.0 / 3.0 * M_PI * rr * rr * rr;
      }
      if (a == 0) g.q_box_geom = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
      if (a == 1) g.q_box_geom = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
      break;
    }
    case perception::Shape::kCompound:
      throw SimError("GeomOf: a compound has no single geom (its parts do)");
  }
  return g;
}

// [-] the soft contacts' constant impedance (solimp): the stiffness below holds for it.
constexpr double kSoftImpedance = 0.95;

// A soft object's contact parameters on a body whose translational inverse weight
// (MuJoCo's body_invweight0, the diagonal it scales a contact's regulariser with) is
// `invweight`: MuJoCo's static contact stiffness is then K / ((1 - d) invweight) for
// solref = (-K, -B) and a constant impedance d (solimp d d), so K follows from the
// catalog's N/m; B from the damping ratio on the effective mass 1 / invweight. Exact
// against the table and any fixed or much heavier body; against a light one (a
// finger) the pair's inverse weights add and the contact is softer by their ratio.
std::string SoftContactXml(const perception::Softness& soft, double invweight) {
  const double d = kSoftImpedance;
  const double k = soft.stiffness_npm * (1 - d) * invweight;
  const double c = 2 * soft.damping_ratio * std::sqrt(soft.stiffness_npm / invweight);
  const double b = c * (1 - d) * invweight;
  // Priority 2, the hand parts' with their own friction (scoop, phalanxes), so that a
  // plush is soft against the hand too (at a lower priority the hand's stiff defaults
  // would win every hand pair). At equal priority MuJoCo takes the larger friction (the
  // soft object's, e.g. the bear's 0.9 against the scoop's 0.3: docs/sim.md, "Soft
  // objects"), the element-wise minimum of the solrefs when one is in the direct
  // (negative) format, which is the soft object's, and the solmix-weighted mean of the
  // solimps, which with 1e9 is the soft object's.
  return " priority=\"2\" solmix=\"1e9\" solref=\"" + F(-k) + " " + F(-b) + "\" solimp=\"" + F(d) +
         " " + F(d) + " 0.001\"";
}

// The bevelled scoop as a convex mesh in the scoop body's frame: a prism across the
// plate's width whose section is the plate, its top falling from the full thickness at
// y = L - bevel to the tip's thickness at y = L, the underside flat.
std::string ScoopBevelAsset(const hand::HandGeometry& g, const HandPhysics& p) {
  if (!(p.scoop_bevel_length_m > 0)) return {};
  const double L = g.scoop_length_m, y0 = L - p.scoop_bevel_length_m, t = p.scoop_thickness_m;
  std::vector<Eigen::Vector2d> section = {{0.0, -t}, {0.0, 0.0}, {y0, 0.0}, {L, -t}};
  if (p.scoop_tip_thickness_m > 0) section.push_back({L, -t + p.scoop_tip_thickness_m});
  std::string vertices;
  for (double x : {g.mid_plane_x_m - g.scoop_width_m / 2, g.mid_plane_x_m + g.scoop_width_m / 2})
    for (const auto& yz : section)
      vertices += (vertices.empty() ? "" : "  ") + V({x, yz.x(), yz.y()});
  return "  <asset>\n    <mesh name=\"" + std::string(names::kScoopBevel) + "\" vertex=\"" +
         vertices + "\"/>\n  </asset>\n";
}

// A hand part's own friction `mu` (the scoop's, the phalanxes') for every pair it is in
// (priority above the objects'; between two such parts MuJoCo takes the larger), or
// nothing when `mu` is 0: the object's.
std::string OwnFrictionXml(double mu) {
  if (!(mu > 0)) return {};
  return " priority=\"2\" friction=\"" + F(mu) + " 0.005 0.0001\"";
}

// The body (and geom, joint) name of a compound's part `part` on object body `body`.
std::string PartBody(const std::string& body, const std::string& part) { return body + "_" + part; }

// Text that may stand in an XML comment (no "--").
std::string CommentText(std::string s) {
  for (size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i)) s[i + 1] = '_';
  return s;
}

const char* kObjectColours[] = {"0.85 0.33 0.10 1", "0.93 0.69 0.13 1", "0.47 0.67 0.19 1",
                                "0.30 0.75 0.93 1", "0.64 0.08 0.18 1", "0.49 0.18 0.56 1"};

}  // namespace

std::string FingerBody(hand::Side side, int phalanx) {
  return phalanx <= 1 ? "finger_" + SideName(side)
                      : "finger_" + SideName(side) + "_" + std::to_string(phalanx);
}
std::string FingerHinge(hand::Side side, int hinge) {
  return "finger_" + SideName(side) + "_hinge_" + std::to_string(hinge);
}
double ShaftRatio(const ServoSpec& servo, int branches) { return branches / servo.pulley_radius_m; }

std::string ArmActuator(int joint) { return "arm_" + std::to_string(joint + 1); }
std::string ObjectBody(int index) { return "object_" + std::to_string(index); }

HandMasses ComputeHandMasses(const hand::HandGeometry& g, const HandPhysics& p,
                             double gripper_mass_kg) {
  HandMasses m;
  m.rigid_kg = p.rigid_density_kgpm3 * g.rigid_length_m * g.finger_width_m * g.rigid_height_m;
  m.flex_kg = p.flex_density_kgpm3 * g.flex_length_m * g.finger_width_m * g.flex_height_m;
  m.scoop_kg = ComputeScoopInertia(g, p).mass_kg;
  const double fingers = 2 * (g.rigid_modules * m.rigid_kg + (g.rigid_modules - 1) * m.flex_kg);
  m.wrist_kg = gripper_mass_kg - fingers - m.scoop_kg - 2 * kShaftMassKg;
  m.total_kg = gripper_mass_kg;
  if (!(m.wrist_kg > 0)) {
    std::ostringstream os;
    os << "the URDF's gripper mass (link 'ssg_hand', " << gripper_mass_kg
       << " kg) is less than the fingers and scoop of the hand model (" << fingers + m.scoop_kg
       << " kg): raise it or lower the densities";
    throw SimError(os.str());
  }
  return m;
}

ScoopInertia ComputeScoopInertia(const hand::HandGeometry& g, const HandPhysics& p) {
  const double rho = p.rigid_density_kgpm3, w = g.scoop_width_m, L = g.scoop_length_m;
  const double t = p.scoop_thickness_m, lb = p.scoop_bevel_length_m, e = p.scoop_tip_thickness_m;
  const double x = g.mid_plane_x_m;
  std::vector<Inertial> parts;
  // The flat plate, top face at z = 0.
  Inertial plate;
  plate.mass = rho * w * (L - lb) * t;
  plate.com = {x, (L - lb) / 2, -t / 2};
  plate.I = BoxInertia(plate.mass, {w, L - lb, t});
  parts.push_back(plate);
  if (lb > 0) {
    // The bevel: a slab as thick as the tip under a right-angled wedge that runs from
    // the plate's top at y = L - lb down to the tip's top at y = L.
    Inertial slab;
    slab.mass = rho * w * lb * e;
    slab.com = {x, L - lb / 2, -t + e / 2};
    slab.I = BoxInertia(slab.mass, {w, lb, e});
    parts.push_back(slab);
    const double a = lb, b = t - e;  // legs along +y and +z from the right angle
    Inertial wedge;
    wedge.mass = rho * w * a * b / 2;
    wedge.com = {x, L - lb + a / 3, -t + e + b / 3};
    const double yy = a * a / 18, zz = b * b / 18, yz = -a * b / 36;  // about the centroid
    wedge.I << wedge.mass * (yy + zz), 0, 0, 0, wedge.mass * (w * w / 12 + zz), -wedge.mass * yz, 0,
        -wedge.mass * yz, wedge.mass * (w * w / 12 + yy);
    parts.push_back(wedge);
  }
  const Inertial all = Merge(parts);
  return {all.mass, all.com, all.I};
}

Eigen::Quaterniond FingerBaseRotation(double theta_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(-theta_rad, Eigen::Vector3d::UnitY()));
}

std::vector<double> FingerSpringRefs(const hand::HandGeometry& g, const HandPhysics& p,
                                     double theta_rad) {
  std::vector<double> refs(g.rigid_modules - 1, 0.0);
  if (!p.finger_pretilt) return refs;
  const HandMasses m = ComputeHandMasses(g, p, 1e9);
  const std::vector<double> tau = StraightFingerGravityTorque(g, m);
  // With {H} z up, gravity's component along the bend direction (sin t, 0, -cos t) is
  // g cos(theta): the torque bends the finger towards its bend direction by that share.
  for (size_t j = 0; j < refs.size(); ++j)
    refs[j] = -tau[j] * std::cos(theta_rad) / p.finger_hinge_stiffness_nm_per_rad;
  return refs;
}

double ScoopSpringRef(const hand::HandGeometry& g, const HandPhysics& p) {
  const ScoopInertia s = ComputeScoopInertia(g, p);
  // Positive rotation about x lifts the tip; gravity pulls it down with m g times the
  // CoM's horizontal distance from the hinge (y cos psi, the plate's own thickness left
  // out as before: 0.2 mrad).
  const double tau = -s.mass_kg * kGravity * s.com.y() * std::cos(p.scoop_rest_rad);
  return p.scoop_rest_rad - tau / p.scoop_hinge_stiffness_nm_per_rad;
}

Eigen::Vector3d FingerTipInBody(const hand::HandGeometry& g) {
  return {0, g.flex_length_m / 2 + g.rigid_length_m, 0};
}
Eigen::Vector3d FingerPhalanxInBody(const hand::HandGeometry& g) {
  return {0, g.flex_length_m / 2 + g.rigid_length_m / 2, 0};
}
Eigen::Vector3d ScoopEdgeInBody(const hand::HandGeometry& g) {
  return {g.mid_plane_x_m, g.scoop_length_m, 0};
}

std::vector<std::string> ObjectNames(const WorldSpec& spec) {
  std::map<std::string, int> count, seen;
  for (size_t i = 0; i < spec.scene.objects.size(); ++i) {
    const std::string& name = spec.scene.objects[i].object;
    if (!spec.catalog.Has(name)) {
      std::string known;
      for (const auto& o : spec.catalog.objects()) known += (known.empty() ? "" : ", ") + o.name;
      throw SimError("scene object " + std::to_string(i) + " '" + name +
                     "' is not in the catalog (known: " + (known.empty() ? "none" : known) + ")");
    }
    ++count[name];
  }
  std::vector<std::string> out;
  for (const auto& p : spec.scene.objects) {
    if (count[p.object] > 1) {
      out.push_back(p.object + "#" + std::to_string(++seen[p.object]));
    } else {
      out.push_back(p.object);
    }
  }
  return out;
}

arm::RobotModel LoadRobot(const WorldSpec& spec) {
  try {
    return spec.urdf_path.empty() ? arm::RobotModel::LoadDefault()
                                  : arm::RobotModel::FromUrdfFile(spec.urdf_path);
  } catch (const std::exception& e) {
    throw SimError(std::string("cannot load the arm: ") + e.what());
  }
}

const arm::LinkInfo& Body7Link(const arm::RobotModel& robot, const std::string& name) {
  for (const auto& l : robot.bodies()[arm::kNumJoints].links)
    if (l.name == name) return l;
  throw SimError("URDF '" + robot.source() + "': no link '" + name +
                 "' rigidly attached to the last link (the simulator splits the arm there)");
}

namespace {

void ValidatePhysics(const PhysicsOptions& o) {
  RequirePositive("physics.timestep_s", o.timestep_s, "s");
  if (o.timestep_s > 0.01)
    throw SimError("world spec: physics.timestep_s = " + F(o.timestep_s) +
                   " s is not allowed; it must be <= 0.01 s (the notes' grasps failed at 2 ms)");
  if (o.solver_iterations < 1 || o.solver_iterations > 10000)
    throw SimError("world spec: physics.solver_iterations = " +
                   std::to_string(o.solver_iterations) + " must be in [1, 10000]");
  RequirePositive("physics.solver_tolerance", o.solver_tolerance, "");
  RequirePositive("physics.contact_timeconst_s", o.contact_timeconst_s, "s");
  RequirePositive("physics.contact_dampratio", o.contact_dampratio, "");
}

void ValidateServo(const std::string& name, const ServoSpec& s) {
  RequirePositive(name + ".stall_torque_nm", s.stall_torque_nm, "N*m");
  RequirePositive(name + ".no_load_speed_radps", s.no_load_speed_radps, "rad/s");
  RequirePositive(name + ".pulley_radius_m", s.pulley_radius_m, "m");
  RequirePositive(name + ".position_gain_nm_per_rad", s.position_gain_nm_per_rad, "N*m/rad");
  RequirePositive(name + ".max_position_rad", s.max_position_rad, "rad");
  RequirePositive(name + ".rotor_inertia_kgm2", s.rotor_inertia_kgm2, "kg*m^2");
}

void ValidateHandPhysics(const HandPhysics& p, const hand::HandGeometry& hand) {
  RequirePositive("hand_physics.rigid_density_kgpm3", p.rigid_density_kgpm3, "kg/m^3");
  RequirePositive("hand_physics.flex_density_kgpm3", p.flex_density_kgpm3, "kg/m^3");
  RequirePositive("hand_physics.finger_hinge_stiffness_nm_per_rad",
                  p.finger_hinge_stiffness_nm_per_rad, "N*m/rad");
  RequireNonNegative("hand_physics.finger_hinge_damping_nms_per_rad",
                     p.finger_hinge_damping_nms_per_rad, "N*m*s/rad");
  RequireNonNegative("hand_physics.finger_hinge_armature_kgm2", p.finger_hinge_armature_kgm2,
                     "kg*m^2");
  RequireFinite("hand_physics.finger_hinge_min_rad", p.finger_hinge_min_rad);
  RequireFinite("hand_physics.finger_hinge_max_rad", p.finger_hinge_max_rad);
  Require(p.finger_hinge_min_rad < 0 && p.finger_hinge_max_rad > 0,
          "world spec: hand_physics.finger_hinge_min_rad must be < 0 < finger_hinge_max_rad");
  RequirePositive("hand_physics.tendon_offset_m", p.tendon_offset_m, "m");
  Require(p.tendon_offset_m < hand.rigid_height_m / 2,
          "world spec: hand_physics.tendon_offset_m must lie inside the phalanx (< " +
              F(hand.rigid_height_m / 2) + " m)");
  RequirePositive("hand_physics.scoop_thickness_m", p.scoop_thickness_m, "m");
  RequireNonNegative("hand_physics.scoop_bevel_length_m", p.scoop_bevel_length_m, "m");
  RequireNonNegative("hand_physics.scoop_tip_thickness_m", p.scoop_tip_thickness_m, "m");
  RequireNonNegative("hand_physics.scoop_friction", p.scoop_friction, "");
  RequireNonNegative("hand_physics.finger_friction", p.finger_friction, "");
  RequireNonNegative("hand_physics.finger_tendon_slack_m", p.finger_tendon_slack_m, "m");
  Require(p.finger_tendon_slack_m <= 0.02,
          "world spec: hand_physics.finger_tendon_slack_m = " + F(p.finger_tendon_slack_m) +
              " m: must be at most 0.02 m");
  Require(p.scoop_bevel_length_m < hand.scoop_length_m,
          "world spec: hand_physics.scoop_bevel_length_m must be shorter than the scoop (" +
              F(hand.scoop_length_m) + " m)");
  Require(p.scoop_tip_thickness_m < p.scoop_thickness_m,
          "world spec: hand_physics.scoop_tip_thickness_m must be less than scoop_thickness_m");
  RequirePositive("hand_physics.scoop_hinge_stiffness_nm_per_rad",
                  p.scoop_hinge_stiffness_nm_per_rad, "N*m/rad");
  RequireNonNegative("hand_physics.scoop_hinge_damping_nms_per_rad",
                     p.scoop_hinge_damping_nms_per_rad, "N*m*s/rad");
  RequirePositive("hand_physics.scoop_heave_stiffness_npm", p.scoop_heave_stiffness_npm, "N/m");
  RequireNonNegative("hand_physics.scoop_heave_damping_nspm", p.scoop_heave_damping_nspm, "N*s/m");
  RequireFinite("hand_physics.scoop_rest_rad", p.scoop_rest_rad);
  Require(p.scoop_hinge_min_rad < p.scoop_rest_rad && p.scoop_rest_rad <= 0 &&
              p.scoop_hinge_max_rad > 0,
          "world spec: hand_physics needs scoop_hinge_min_rad < scoop_rest_rad <= 0 < "
          "scoop_hinge_max_rad");
  RequirePositive("hand_physics.friction", p.friction, "");
}

void ValidateArmServo(const ArmServoSpec& a) {
  for (int i = 0; i < arm::kNumJoints; ++i) {
    RequirePositive("arm_servo.kp_nm_per_rad[" + std::to_string(i) + "]", a.kp_nm_per_rad[i],
                    "N*m/rad");
    RequireNonNegative("arm_servo.armature_kgm2[" + std::to_string(i) + "]", a.armature_kgm2[i],
                       "kg*m^2");
  }
  RequireNonNegative("arm_servo.damping_ratio", a.damping_ratio, "");
}

void ValidateTable(const perception::TableSpec& t) {
  RequireFinite("scene.table.top_z_m", t.top_z_m);
  RequirePositive("scene.table.thickness_m", t.thickness_m, "m");
  RequirePositive("scene.table.size_xy_m.x", t.size_xy_m.x(), "m");
  RequirePositive("scene.table.size_xy_m.y", t.size_xy_m.y(), "m");
}

// `what` names the part in the messages.
void ValidateObjectPart(const perception::ObjectPart& part, const std::string& what) {
  Require(part.shape != perception::Shape::kCompound,
          "world spec: " + what + " is a compound (parts are primitives)");
  for (int k = 0; k < 3; ++k) RequirePositive(what + " size_m", part.size_m[k], "m");
  for (int k = 0; k < 3; ++k) RequireFinite(what + " center_m", part.center_m[k]);
  Require(part.axis >= 0 && part.axis <= 2, "world spec: " + what + " axis must be 0, 1 or 2");
  if (part.joint) {
    for (int k = 0; k < 3; ++k) RequireFinite(what + " joint.anchor_m", part.joint->anchor_m[k]);
    RequirePositive(what + " joint.stiffness_nm_per_rad", part.joint->stiffness_nm_per_rad,
                    "N*m/rad");
    RequireNonNegative(what + " joint.damping_nms_per_rad", part.joint->damping_nms_per_rad,
                       "N*m*s/rad");
  }
}

// `what` names the object in the messages.
void ValidateObject(const perception::PlacedObject& placed, const perception::ObjectSpec& o,
                    const std::string& what) {
  for (int k = 0; k < 3; ++k) RequirePositive(what + " size_m", o.size_m[k], "m");
  RequirePositive(what + " mass_kg", o.mass_kg, "kg");
  if (o.friction) RequirePositive(what + " friction", *o.friction, "");
  RequireFinite(what + " x_m", placed.x_m);
  RequireFinite(what + " y_m", placed.y_m);
  RequireFinite(what + " yaw_rad", placed.yaw_rad);
  RequireNonNegative(what + " lift_m", placed.lift_m, "m");
  Require(o.axis >= 0 && o.axis <= 2, "world spec: " + what + " axis must be 0, 1 or 2");
  Require(o.shape != perception::Shape::kCompound || !o.parts.empty(),
          "world spec: " + what + " is a compound without parts");
  Require(o.shape == perception::Shape::kCompound || o.parts.empty(),
          "world spec: " + what + " has parts but is not a compound");
  Require(o.parts.empty() || !o.parts.front().joint,
          "world spec: " + what + " part '" + (o.parts.empty() ? "" : o.parts.front().name) +
              "' is the root (the first part): it has no joint");
  for (const auto& part : o.parts) ValidateObjectPart(part, what + " part '" + part.name + "'");
  if (o.soft) {
    RequirePositive(what + " soft.stiffness_npm", o.soft->stiffness_npm, "N/m");
    RequirePositive(what + " soft.damping_ratio", o.soft->damping_ratio, "");
  }
}

}  // namespace

void ValidateSpec(const WorldSpec& spec, const arm::RobotModel& robot) {
  try {
    spec.hand.Validate();
  } catch (const std::exception& e) {
    throw SimError(e.what());
  }
  try {
    robot.ValidateJoints(spec.q_initial_rad, "world spec: q_initial_rad");
  } catch (const std::exception& e) {
    throw SimError(e.what());
  }
  RequireFinite("fingers.theta_left_rad", spec.fingers.theta_left_rad);
  RequireFinite("fingers.theta_right_rad", spec.fingers.theta_right_rad);
  ValidatePhysics(spec.physics);
  ValidateServo("finger_servo", spec.finger_servo);
  ValidateServo("scoop_servo", spec.scoop_servo);
  RequireNonNegative("ft_noise_n", spec.ft_noise_n, "N");
  ValidateHandPhysics(spec.hand_physics, spec.hand);
  ValidateArmServo(spec.arm_servo);
  ValidateTable(spec.scene.table);
  const std::vector<std::string> names = ObjectNames(spec);
  for (size_t i = 0; i < spec.scene.objects.size(); ++i) {
    const auto& placed = spec.scene.objects[i];
    ValidateObject(placed, spec.catalog.Get(placed.object), "object '" + names[i] + "'");
  }
}

namespace {

// What the sections of the MJCF share: the models it is generated from and what is
// derived from them once.
struct Cell {
  const WorldSpec& spec;
  const arm::RobotModel& robot;
  const hand::HandModel hand_model;
  const arm::LinkInfo& adapter;
  const arm::LinkInfo& gripper;
  const HandMasses masses;
  // The tool body starts where the adapter is bolted to the sensor's tool side.
  const Eigen::Isometry3d X_7_S;
  const Eigen::Isometry3d X_S_H;
};

Cell MakeCell(const WorldSpec& spec, const arm::RobotModel& robot) {
  const arm::LinkInfo& adapter = Body7Link(robot, "ssg_adapter");
  const arm::LinkInfo& gripper = Body7Link(robot, "ssg_hand");
  return Cell{spec,
              robot,
              hand::HandModel(spec.hand),
              adapter,
              gripper,
              ComputeHandMasses(spec.hand, spec.hand_physics, gripper.mass_kg),
              adapter.X_body_link,
              adapter.X_body_link.inverse() * robot.X_7_hand()};
}

// The model's header: compiler, physics options, sizes, offscreen buffer.
void WriteHeader(std::ostream& x, const Cell& c) {
  const PhysicsOptions& o = c.spec.physics;
  x << "<mujoco model=\"ssg_cell\">\n"
    << "  <!-- Generated by ssg::sim::BuildMjcf from " << c.robot.source()
    << ", ssg::hand::HandGeometry and the scene; docs/sim.md. The arm joints, the\n"
       "       tendon servos and the gravity compensation are driven by ssg::sim::World:\n"
       "       on its own this model has no controller. -->\n"
    << "  <compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"auto\"/>\n"
    << "  <option timestep=\"" << F(o.timestep_s) << "\" integrator=\""
    << (o.implicit_integrator ? "implicit" : "Euler")
    << "\" cone=\"elliptic\" solver=\"Newton\" iterations=\"" << o.solver_iterations
    << "\" tolerance=\"" << F(o.solver_tolerance) << "\" gravity=\"0 0 " << F(-kGravity) << "\">\n"
    << "    <flag multiccd=\"enable\"/>\n"
    << "  </option>\n"
    << "  <size njmax=\"1000\" nconmax=\"300\"/>\n"
    << "  <visual><global offwidth=\"1920\" offheight=\"1080\"/>"
       "<quality shadowsize=\"2048\"/></visual>\n";
}

// The default contact parameters and the geom classes with their collision bits.
void WriteDefaults(std::ostream& x, const Cell& c) {
  const PhysicsOptions& o = c.spec.physics;
  x << "  <default>\n"
    << "    <geom condim=\"3\" solref=\"" << F(o.contact_timeconst_s) << " "
    << F(o.contact_dampratio) << "\" solimp=\"0.95 0.99 0.001\" friction=\""
    << F(c.spec.hand_physics.friction) << " 0.005 0.0001\"/>\n"
    << "    <joint solreflimit=\"0.002 1\" solimplimit=\"0.99 0.999 0.001\"/>\n"
    << "    <site size=\"0.002\" rgba=\"0.9 0.1 0.1 1\" group=\"4\"/>\n"
    // Collision bits: 1 = objects; 8 = the table, which takes every contact type but
    // the bevelled scoop's (32, below); arm 2, collides with objects and table only (the
    // planner keeps the arm off itself); hand 4, collides with the world and with itself
    // (fingers on the scoop, on each other); 16 = the scoop's underside, table only.
    << "    <default class=\"arm\"><geom contype=\"2\" conaffinity=\"1\" "
       "rgba=\"0.93 0.45 0.1 1\"/></default>\n"
    << "    <default class=\"hand\"><geom contype=\"4\" conaffinity=\"5\" "
       "rgba=\"0.25 0.25 0.28 1\"/></default>\n"
    << "    <default class=\"flex\"><geom contype=\"0\" conaffinity=\"0\" "
       "rgba=\"0.1 0.1 0.1 1\"/></default>\n"
    << "    <default class=\"object\"><geom contype=\"1\" conaffinity=\"1\" priority=\"1\"/>"
       "</default>\n"
    << "  </default>\n";
}

// Table: seen (rays, images) as its box, touched as the plane of its top. MuJoCo's
// box-box collider returns phantom contacts a box deep for boxes resting face to face
// on a large box (docs/sim.md); its plane colliders are exact. The plane is unbounded:
// nothing falls off the table's edges.
void WriteTable(std::ostream& x, const perception::TableSpec& t) {
  x << "    <geom name=\"" << names::kTable << "\" type=\"box\" contype=\"0\" conaffinity=\"0\" "
    << "pos=\"" << F(t.center_xy_m.x()) << " " << F(t.center_xy_m.y()) << " "
    << F(t.top_z_m - t.thickness_m / 2) << "\" size=\"" << F(t.size_xy_m.x() / 2) << " "
    << F(t.size_xy_m.y() / 2) << " " << F(t.thickness_m / 2) << "\" rgba=\"0.75 0.7 0.6 1\"/>\n";
  x << "    <geom name=\"" << names::kTableTop << "\" type=\"plane\" contype=\"8\" "
    << "conaffinity=\"23\" group=\"" << kCollisionOnlyGroup << "\" pos=\"" << F(t.center_xy_m.x())
    << " " << F(t.center_xy_m.y()) << " " << F(t.top_z_m) << "\" size=\"" << F(t.size_xy_m.x() / 2)
    << " " << F(t.size_xy_m.y() / 2) << " 0.01\"/>\n";
}

// The indentation of the arm's body `i` (0..7) in the worldbody; the tool, the hand
// and the hand's parts nest below body 7.
std::string ArmBodyIndent(int i) { return std::string(4 + 2 * i, ' '); }

// Arm: body 0 welded to the world, bodies 1..7 on the revolute joints with damping
// `kd`. The bodies are left open: the tool and the hand nest in body 7.
void OpenArmBodies(std::ostream& x, const Cell& c, const arm::JointVector& kd) {
  const auto& bodies = c.robot.bodies();
  const auto& joints = c.robot.joints();
  std::string indent = ArmBodyIndent(0);
  x << indent << "<body name=\"" << bodies[0].name << "\">\n";
  {
    std::vector<Inertial> parts;
    for (const auto& l : bodies[0].links)
      parts.push_back(LinkInertial(l, Eigen::Isometry3d::Identity()));
    x << indent << "  " << InertialXml(Merge(parts)) << "\n";
    for (const auto& s : bodies[0].shapes)
      x << indent << "  " << ShapeXml(s, Eigen::Isometry3d::Identity(), "arm") << "\n";
  }
  for (int i = 0; i < arm::kNumJoints; ++i) {
    indent = ArmBodyIndent(i + 1);
    const arm::JointInfo& j = joints[i];
    const arm::BodyInfo& b = bodies[i + 1];
    x << indent << "<body name=\"" << b.name << "\" " << Pose(j.X_parent_joint) << ">\n";
    x << indent << "  <joint name=\"" << j.name << "\" type=\"hinge\" axis=\"" << V(j.axis)
      << "\" range=\"" << F(j.lower_rad) << " " << F(j.upper_rad) << "\" armature=\""
      << F(c.spec.arm_servo.armature_kgm2[i]) << "\" damping=\"" << F(kd[i]) << "\"/>\n";
    std::vector<Inertial> parts;
    for (const auto& l : b.links) {
      if (l.name == c.adapter.name || l.name == c.gripper.name) continue;
      parts.push_back(LinkInertial(l, Eigen::Isometry3d::Identity()));
    }
    x << indent << "  " << InertialXml(Merge(parts)) << "\n";
    for (const auto& s : b.shapes) {
      // Body 7: link 7 and the sensor here; the adapter on the tool; shapes of other
      // parts (the planner's gripper boxes) are not the URDF's.
      bool urdf_link = false;
      for (const auto& l : b.links) urdf_link |= l.name == s.name;
      if (!urdf_link || s.name == c.adapter.name || s.name == c.gripper.name) continue;
      x << indent << "  " << ShapeXml(s, Eigen::Isometry3d::Identity(), "arm") << "\n";
    }
  }
}

// The F/T sensor splits body 7: the tool (adapter + gripper) is a welded child body,
// and MuJoCo's force/torque sensors on its site read the interaction with link 7. The
// body is left open: the hand nests in it.
void OpenToolBody(std::ostream& x, const Cell& c, const std::string& indent) {
  x << indent << "<body name=\"" << names::kTool << "\" " << Pose(c.X_7_S) << ">\n";
  x << indent << "  " << InertialXml(LinkInertial(c.adapter, c.X_7_S.inverse())) << "\n";
  // S is the URDF's sensor frame (link ft_sensor): the sensor reads about its origin.
  const Eigen::Isometry3d X_tool_S =
      c.X_7_S.inverse() * Body7Link(c.robot, "ft_sensor").X_body_link;
  x << indent << "  <site name=\"" << names::kFtSite << "\" " << Pose(X_tool_S) << "/>\n";
  for (const auto& s : c.robot.bodies()[arm::kNumJoints].shapes)
    if (s.name == c.adapter.name)
      x << indent << "  " << ShapeXml(s, c.X_7_S.inverse(), "arm") << "\n";
}

// The wrist (motors, electronics, housing) takes the URDF's gripper mass less the
// moving parts, its CoM placed so that the whole gripper's CoM is the URDF's: the
// wrench compensation, which reads the URDF, then models the same tool.
Inertial WristInertial(const Cell& c, const Eigen::Vector3d& wrist_size) {
  const hand::HandGeometry& g = c.spec.hand;
  const HandPhysics& hp = c.spec.hand_physics;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const double finger_kg =
      g.rigid_modules * c.masses.rigid_kg + (g.rigid_modules - 1) * c.masses.flex_kg;
  for (hand::Side side : {hand::Side::kLeft, hand::Side::kRight}) {
    // A straight finger's CoM lies on its backbone, dovetail_offset_m off the dovetail
    // axis: taken at the angles the model is built with (turning a dovetail later moves
    // the gripper's CoM by at most 2 x 33 g x offset / 0.6 kg, 2 mm at 20 mm).
    double y_moment = 0, y = 0;
    for (int k = 0; k < g.rigid_modules; ++k) {
      y_moment += c.masses.rigid_kg * (y + g.rigid_length_m / 2);
      y += g.rigid_length_m;
      if (k + 1 < g.rigid_modules) {
        y_moment += c.masses.flex_kg * (y + g.flex_length_m / 2);
        y += g.flex_length_m;
      }
    }
    const double theta =
        side == hand::Side::kLeft ? c.spec.fingers.theta_left_rad : c.spec.fingers.theta_right_rad;
    moment += finger_kg * c.hand_model.FingerRoot(side, theta) + Eigen::Vector3d(0, y_moment, 0);
  }
  const double psi = hp.scoop_rest_rad;
  const ScoopInertia scoop = ComputeScoopInertia(g, hp);
  moment += scoop.mass_kg * (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitX()) * scoop.com);
  moment += kShaftMassKg * Eigen::Vector3d(g.mid_plane_x_m, kShaftY, g.finger_base_z_m);
  moment += kShaftMassKg * Eigen::Vector3d(g.mid_plane_x_m, kShaftY, kScoopGuideZ);
  Inertial w;
  w.mass = c.masses.wrist_kg;
  w.com = (c.gripper.mass_kg * c.gripper.p_link_com_m - moment) / c.masses.wrist_kg;
  w.I = BoxInertia(c.masses.wrist_kg, wrist_size);
  return w;
}

// The servos' output shafts as slide joints (see tendon_servo.h): the rope ends ride
// on them, running to guides straight ahead, so the tendon pays in exactly what the
// shaft winds. The armature is the rotor's inertia reflected through the gear.
void WriteServoShafts(std::ostream& x, const Cell& c, const std::string& indent) {
  const hand::HandGeometry& g = c.spec.hand;
  const double mid = g.mid_plane_x_m;
  const double x_left = c.hand_model.FingerBase(hand::Side::kLeft).x();
  const double x_right = c.hand_model.FingerBase(hand::Side::kRight).x();
  const double zb = g.finger_base_z_m;
  for (int k = 0; k < 2; ++k) {
    const ServoSpec& sv = k == 0 ? c.spec.finger_servo : c.spec.scoop_servo;
    const double ratio = ShaftRatio(sv, k == 0 ? 2 : 1);
    const std::string name = k == 0 ? names::kFingerShaft : names::kScoopShaft;
    x << indent << "<body name=\"" << name << "\">\n";
    x << indent << "  <joint name=\"" << name << "\" type=\"slide\" axis=\"0 -1 0\" range=\""
      << F(-kShaftBacklashRad / ratio) << " "
      << F((sv.max_position_rad + kShaftBacklashRad) / ratio) << "\" armature=\""
      << F(sv.rotor_inertia_kgm2 * ratio * ratio) << "\"/>\n";
    x << indent << "  <inertial pos=\"" << V({mid, kShaftY, k == 0 ? zb : kScoopGuideZ})
      << "\" mass=\"" << F(kShaftMassKg) << "\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n";
    if (k == 0) {
      x << indent << "  <site name=\"finger_shaft_left\" pos=\"" << V({x_left, kShaftY, zb})
        << "\"/>\n";
      x << indent << "  <site name=\"finger_shaft_right\" pos=\"" << V({x_right, kShaftY, zb})
        << "\"/>\n";
    } else {
      x << indent << "  <site name=\"scoop_shaft\" pos=\"" << V({mid, kShaftY, kScoopGuideZ})
        << "\"/>\n";
    }
    x << indent << "</body>\n";
  }
  x << indent << "<site name=\"finger_guide_left\" pos=\"" << V({x_left, kGuideY, zb}) << "\"/>\n";
  x << indent << "<site name=\"finger_guide_right\" pos=\"" << V({x_right, kGuideY, zb})
    << "\"/>\n";
  x << indent << "<site name=\"scoop_guide\" pos=\"" << V({mid, kGuideY, kScoopGuideZ}) << "\"/>\n";
}

// Scoop: a plate on a passive flexible hinge along x at {H}'s origin.
void WriteScoop(std::ostream& x, const Cell& c, const std::string& indent) {
  const hand::HandGeometry& g = c.spec.hand;
  const HandPhysics& hp = c.spec.hand_physics;
  const double mid = g.mid_plane_x_m;
  x << indent << "<body name=\"" << names::kScoop << "\">\n";
  // The flexure is compliant across the plate too: without this the back corners,
  // right under the hinge, meet the table with the whole arm's inertia behind them and
  // the sliding scoop chatters (docs/sim.md).
  x << indent << "  <joint name=\"" << names::kScoopHeave
    << "\" type=\"slide\" axis=\"0 0 1\" stiffness=\"" << F(hp.scoop_heave_stiffness_npm)
    << "\" damping=\"" << F(hp.scoop_heave_damping_nspm) << "\" range=\"" << F(-kScoopHeaveRangeM)
    << " " << F(kScoopHeaveRangeM) << "\"/>\n";
  x << indent << "  <joint name=\"" << names::kScoopHinge
    << "\" type=\"hinge\" axis=\"1 0 0\" stiffness=\"" << F(hp.scoop_hinge_stiffness_nm_per_rad)
    << "\" springref=\"" << F(ScoopSpringRef(g, hp)) << "\" damping=\""
    << F(hp.scoop_hinge_damping_nms_per_rad) << "\" armature=\"1e-5\" range=\""
    << F(hp.scoop_hinge_min_rad) << " " << F(hp.scoop_hinge_max_rad) << "\"/>\n";
  {
    const ScoopInertia scoop = ComputeScoopInertia(g, hp);
    Inertial in;
    in.mass = scoop.mass_kg;
    in.com = scoop.com;
    in.I = scoop.I_com;
    x << indent << "  " << InertialXml(in) << "\n";
  }
  // With a bevel the scoop is two geoms of one shape: the plate's box touches the table
  // only (box-plane: exact, as without a bevel), the bevelled plate, one convex mesh
  // without internal edges, touches objects and fingers (a plate box and a separate
  // wedge would meet in an edge that catches an object's bottom edge riding up).
  const bool bevel = hp.scoop_bevel_length_m > 0;
  x << indent << "  <geom class=\"hand\" name=\"scoop_plate\" type=\"box\" size=\""
    << V({g.scoop_width_m / 2, g.scoop_length_m / 2, hp.scoop_thickness_m / 2}) << "\" pos=\""
    << V({mid, g.scoop_length_m / 2, -hp.scoop_thickness_m / 2})
    << (bevel ? "\" contype=\"16\" conaffinity=\"0\" group=\"" + std::to_string(kCollisionOnlyGroup)
              : std::string())
    << "\" rgba=\"0.35 0.35 0.4 1\"/>\n";
  if (bevel) {
    x << indent << "  <geom class=\"hand\" name=\"" << names::kScoopBevel
      << "\" type=\"mesh\" mesh=\"" << names::kScoopBevel << "\" contype=\"32\""
      << OwnFrictionXml(hp.scoop_friction) << " rgba=\"0.35 0.35 0.4 1\"/>\n";
  }
  x << indent << "  <site name=\"scoop_anchor\" pos=\"" << V({mid, g.scoop_length_m / 2, 0})
    << "\"/>\n";
  x << indent << "</body>\n";
}

// Phalanx k >= 2 of a finger, opened at `in` and left open: the hinge in the middle
// of the flexible module before it, the module's distal half, the phalanx, the next
// module's proximal half and the tendon's sites.
void OpenPhalanx(std::ostream& x, const Cell& c, hand::Side side, int k, double spring_ref,
                 const std::string& in) {
  const hand::HandGeometry& g = c.spec.hand;
  const HandPhysics& hp = c.spec.hand_physics;
  const double rl = g.rigid_length_m, fl = g.flex_length_m, off = hp.tendon_offset_m;
  const std::string rigid_size = V({g.finger_width_m / 2, rl / 2, g.rigid_height_m / 2});
  const std::string flex_size = V({g.finger_width_m / 2, fl / 4, g.flex_height_m / 2});
  const double dz = g.dovetail_offset_m;
  const std::string body = FingerBody(side, k);
  const double y0 = k == 2 ? rl + fl / 2 : rl + fl;
  x << in << "<body name=\"" << body << "\" pos=\"" << V({0, y0, k == 2 ? dz : 0.0}) << "\">\n";
  x << in << "  <joint name=\"" << FingerHinge(side, k - 1)
    << "\" type=\"hinge\" axis=\"-1 0 0\" stiffness=\"" << F(hp.finger_hinge_stiffness_nm_per_rad)
    << "\" springref=\"" << F(spring_ref) << "\" damping=\""
    << F(hp.finger_hinge_damping_nms_per_rad) << "\" armature=\""
    << F(hp.finger_hinge_armature_kgm2) << "\" range=\"" << F(hp.finger_hinge_min_rad) << " "
    << F(hp.finger_hinge_max_rad) << "\"/>\n";
  x << in << "  <geom class=\"flex\" name=\"" << body << "_flex_in\" type=\"box\" size=\""
    << flex_size << "\" pos=\"" << V({0, fl / 4, 0}) << "\" mass=\"" << F(c.masses.flex_kg / 2)
    << "\"/>\n";
  x << in << "  <geom class=\"hand\" name=\"" << body << "_phalanx\" type=\"box\" size=\""
    << rigid_size << "\" pos=\"" << V({0, fl / 2 + rl / 2, 0}) << "\" mass=\""
    << F(c.masses.rigid_kg) << "\"" << OwnFrictionXml(hp.finger_friction) << "/>\n";
  if (k < g.rigid_modules) {
    x << in << "  <geom class=\"flex\" name=\"" << body << "_flex\" type=\"box\" size=\""
      << flex_size << "\" pos=\"" << V({0, fl / 2 + rl + fl / 4, 0}) << "\" mass=\""
      << F(c.masses.flex_kg / 2) << "\"/>\n";
  }
  x << in << "  <site name=\"" << body << "_in\" pos=\"" << V({0, fl / 2, -off}) << "\"/>\n";
  x << in << "  <site name=\"" << body << "_out\" pos=\"" << V({0, fl / 2 + rl, -off}) << "\"/>\n";
}

// A finger: the dovetail body carries the first phalanx; each flexible module is a
// hinge in its middle, its two halves on the neighbouring phalanxes.
void WriteFinger(std::ostream& x, const Cell& c, hand::Side side, const std::string& indent) {
  const hand::HandGeometry& g = c.spec.hand;
  const HandPhysics& hp = c.spec.hand_physics;
  const double rl = g.rigid_length_m, fl = g.flex_length_m, off = hp.tendon_offset_m;
  const std::string rigid_size = V({g.finger_width_m / 2, rl / 2, g.rigid_height_m / 2});
  const std::string flex_size = V({g.finger_width_m / 2, fl / 4, g.flex_height_m / 2});
  const double theta =
      side == hand::Side::kLeft ? c.spec.fingers.theta_left_rad : c.spec.fingers.theta_right_rad;
  const std::vector<double> refs = FingerSpringRefs(g, hp, theta);
  const std::string base = FingerBody(side, 1);
  std::string in = indent;
  x << in << "<body name=\"" << base << "\" pos=\"" << V(c.hand_model.FingerBase(side))
    << "\" quat=\"" << Q(FingerBaseRotation(theta)) << "\">\n";
  // The backbone runs dovetail_offset_m above the axis in the base's frame (its -z is
  // the bend direction): turning the dovetail carries the finger around it. The tendon
  // enters on the axis, so its length still does not depend on the angle.
  const double dz = g.dovetail_offset_m;
  x << in << "  <geom class=\"hand\" name=\"" << base << "_phalanx\" type=\"box\" size=\""
    << rigid_size << "\" pos=\"" << V({0, rl / 2, dz}) << "\" mass=\"" << F(c.masses.rigid_kg)
    << "\"" << OwnFrictionXml(hp.finger_friction) << "/>\n";
  x << in << "  <geom class=\"flex\" name=\"" << base << "_flex\" type=\"box\" size=\"" << flex_size
    << "\" pos=\"" << V({0, rl + fl / 4, dz}) << "\" mass=\"" << F(c.masses.flex_kg / 2)
    << "\"/>\n";
  x << in << "  <site name=\"" << base << "_in\" pos=\"0 0 0\"/>\n";
  x << in << "  <site name=\"" << base << "_out\" pos=\"" << V({0, rl, dz - off}) << "\"/>\n";
  for (int k = 2; k <= g.rigid_modules; ++k) {
    in += "  ";
    OpenPhalanx(x, c, side, k, refs[k - 2], in);
  }
  for (int k = g.rigid_modules; k >= 2; --k) {
    x << in << "</body>\n";
    in.resize(in.size() - 2);
  }
  x << in << "</body>\n";
}

// The SSG in {H}: the wrist, the servos' shafts, the scoop and the fingers.
void WriteHand(std::ostream& x, const Cell& c, const std::string& indent) {
  const hand::HandGeometry& g = c.spec.hand;
  x << indent << "<body name=\"" << names::kHand << "\" " << Pose(c.X_S_H) << ">\n";
  const Eigen::Vector3d wrist_size(g.wrist_width_m, g.wrist_depth_m, g.wrist_height_m);
  const Eigen::Vector3d wrist_centre(g.mid_plane_x_m, -g.wrist_depth_m / 2, g.wrist_height_m / 2);
  x << indent << "  " << InertialXml(WristInertial(c, wrist_size)) << "\n";
  x << indent << "  <geom class=\"hand\" name=\"wrist\" type=\"box\" size=\"" << V(wrist_size / 2)
    << "\" pos=\"" << V(wrist_centre) << "\"/>\n";
  WriteServoShafts(x, c, indent + "  ");
  WriteScoop(x, c, indent + "  ");
  for (hand::Side side : {hand::Side::kLeft, hand::Side::kRight})
    WriteFinger(x, c, side, indent + "  ");
  x << indent << "</body>\n";
}

// The arm, the tool and the hand on it, as nested bodies.
void WriteRobot(std::ostream& x, const Cell& c, const arm::JointVector& kd) {
  OpenArmBodies(x, c, kd);
  const std::string tool_indent = ArmBodyIndent(arm::kNumJoints + 1);
  OpenToolBody(x, c, tool_indent);
  WriteHand(x, c, tool_indent + "  ");
  x << tool_indent << "</body>\n";  // tool
  for (int i = arm::kNumJoints; i >= 0; --i) x << ArmBodyIndent(i) << "</body>\n";
}

// A compound object's parts: the first part on the free body `body`, the others on
// it, rigidly or on a ball joint with a spring (a plush toy's limbs); the mass spread by
// volume (uniform density), docs/formats.md. `soft_xml` gives a part's body's soft
// contact parameters.
void WriteCompoundParts(std::ostream& x, const perception::ObjectSpec& o, const std::string& body,
                        const std::string& friction, const std::string& rgba,
                        const std::function<std::string(const std::string&)>& soft_xml) {
  std::vector<ObjectGeom> geoms;
  double volume = 0;
  for (const auto& part : o.parts) {
    geoms.push_back(GeomOf(part.shape, part.size_m, part.axis));
    volume += geoms.back().volume_m3;
  }
  for (size_t k = 0; k < o.parts.size(); ++k) {
    const auto& part = o.parts[k];
    const std::string name = k == 0 ? body : PartBody(body, part.name);
    std::string in = "      ";
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const std::string b = part.joint ? name : body;
    if (part.joint) {
      origin = part.joint->anchor_m;
      x << in << "<body name=\"" << name << "\" pos=\"" << V(origin) << "\">\n";
      in += "  ";
      x << in << "<joint name=\"" << name << "\" type=\"ball\" stiffness=\""
        << F(part.joint->stiffness_nm_per_rad) << "\" damping=\""
        << F(part.joint->damping_nms_per_rad) << "\"/>\n";
    }
    x << in << "<geom class=\"object\" name=\"" << name << "\" type=\"" << geoms[k].type
      << "\" size=\"" << geoms[k].size << "\" pos=\"" << V(part.center_m - origin) << "\" quat=\""
      << Q(geoms[k].q_box_geom) << "\" mass=\"" << F(o.mass_kg * geoms[k].volume_m3 / volume)
      << "\" friction=\"" << friction << "\"" << soft_xml(b) << " rgba=\"" << rgba << "\"/>\n";
    if (part.joint) x << "      </body>\n";
  }
}

// The scene's objects, each a free body. A soft object's contact parameters on a body
// come from its inverse weight in `object_invweight` (the first compile, BuildMjcf);
// before that, from the object's mass.
void WriteObjects(std::ostream& x, const WorldSpec& spec,
                  const std::map<std::string, double>& object_invweight) {
  const std::vector<std::string> object_names = ObjectNames(spec);
  for (size_t i = 0; i < spec.scene.objects.size(); ++i) {
    const auto& placed = spec.scene.objects[i];
    const auto& o = spec.catalog.Get(placed.object);
    const Eigen::Isometry3d X = perception::PlacedObjectPose(placed, o, spec.scene.table);
    const std::string body = ObjectBody(static_cast<int>(i));
    const std::string friction = F(o.friction.value_or(0.5)) + " 0.005 0.0001";
    const std::string rgba = kObjectColours[i % 6];
    auto soft_xml = [&](const std::string& b) -> std::string {
      if (!o.soft) return {};
      const auto it = object_invweight.find(b);
      return SoftContactXml(*o.soft, it != object_invweight.end() ? it->second : 1 / o.mass_kg);
    };
    x << "    <body name=\"" << body << "\" " << Pose(X) << ">\n"
      << "      <!-- " << CommentText(object_names[i]) << " -->\n"
      << "      <freejoint name=\"" << body << "\"/>\n";
    if (o.shape != perception::Shape::kCompound) {
      const ObjectGeom geom = GeomOf(o.shape, o.size_m, o.axis);
      x << "      <geom class=\"object\" name=\"" << body << "\" type=\"" << geom.type
        << "\" size=\"" << geom.size << "\" quat=\"" << Q(geom.q_box_geom) << "\" mass=\""
        << F(o.mass_kg) << "\" friction=\"" << friction << "\"" << soft_xml(body) << " rgba=\""
        << rgba << "\"/>\n";
    } else {
      WriteCompoundParts(x, o, body, friction, rgba, soft_xml);
    }
    x << "    </body>\n";
  }
}

// A compound's jointed parts overlap one another where the real object is one piece
// (a plush's limbs sewn to its body): their springs, not contacts, keep them apart.
// MuJoCo already skips each part against the free body it hangs on.
void WriteContactExcludes(std::ostream& x, const WorldSpec& spec) {
  std::string excludes;
  for (size_t i = 0; i < spec.scene.objects.size(); ++i) {
    const auto& o = spec.catalog.Get(spec.scene.objects[i].object);
    std::vector<std::string> jointed;
    for (const auto& part : o.parts)
      if (part.joint) jointed.push_back(PartBody(ObjectBody(static_cast<int>(i)), part.name));
    for (size_t a = 0; a < jointed.size(); ++a)
      for (size_t b = a + 1; b < jointed.size(); ++b)
        excludes += "    <exclude body1=\"" + jointed[a] + "\" body2=\"" + jointed[b] + "\"/>\n";
  }
  if (!excludes.empty()) x << "  <contact>\n" << excludes << "  </contact>\n";
}

// Tendons: one through both fingers with a pulley between the branches (the
// differential: one tension in both, a blocked finger lets the other go on), one for
// the scoop.
void WriteTendons(std::ostream& x, const WorldSpec& spec, const std::array<double, 2>& rope_m) {
  // A rope: the length limit is the tendon's length at rest (fingers straight, scoop at
  // rest, shafts at 0), so it only pulls.
  const std::string rope =
      "\" limited=\"true\" solreflimit=\"0.002 1\" "
      "solimplimit=\"0.99 0.999 0.001\" width=\"0.0008\" "
      "rgba=\"0.9 0.9 0.2 1\" range=\"0 ";
  x << "  <tendon>\n    <spatial name=\"" << names::kFingerTendon << rope
    << F(rope_m[0] + spec.hand_physics.finger_tendon_slack_m) << "\">\n";
  for (hand::Side side : {hand::Side::kLeft, hand::Side::kRight}) {
    const std::string s = SideName(side);
    if (side == hand::Side::kRight) x << "      <pulley divisor=\"1\"/>\n";
    x << "      <site site=\"finger_shaft_" << s << "\"/>\n";
    x << "      <site site=\"finger_guide_" << s << "\"/>\n";
    for (int k = 1; k <= spec.hand.rigid_modules; ++k) {
      x << "      <site site=\"" << FingerBody(side, k) << "_in\"/>\n";
      x << "      <site site=\"" << FingerBody(side, k) << "_out\"/>\n";
    }
  }
  x << "    </spatial>\n    <spatial name=\"" << names::kScoopTendon << rope << F(rope_m[1])
    << "\">\n"
    << "      <site site=\"scoop_shaft\"/>\n      <site site=\"scoop_guide\"/>\n"
    << "      <site site=\"scoop_anchor\"/>\n    </spatial>\n  </tendon>\n";
}

// Actuators: the arm's joint torques; the servos' torques on their shafts. The arm's
// are not limited here: the servo's D term is the joints' damping, which the actuator
// compensates on top of the effort-limited net torque (World's Control()).
void WriteActuators(std::ostream& x, const std::array<arm::JointInfo, arm::kNumJoints>& joints) {
  x << "  <actuator>\n";
  for (int i = 0; i < arm::kNumJoints; ++i) {
    x << "    <motor name=\"" << ArmActuator(i) << "\" joint=\"" << joints[i].name
      << "\" gear=\"1\" ctrllimited=\"false\"/>\n";
  }
  x << "    <motor name=\"" << names::kFingerMotor << "\" joint=\"" << names::kFingerShaft
    << "\" gear=\"1\"/>\n";
  x << "    <motor name=\"" << names::kScoopMotor << "\" joint=\"" << names::kScoopShaft
    << "\" gear=\"1\"/>\n";
  x << "  </actuator>\n";
}

// The F/T sensor's force and torque on its site.
void WriteSensors(std::ostream& x) {
  x << "  <sensor>\n    <force name=\"" << names::kFtForce << "\" site=\"" << names::kFtSite
    << "\"/>\n    <torque name=\"" << names::kFtTorque << "\" site=\"" << names::kFtSite
    << "\"/>\n  </sensor>\n";
}

// The MJCF with the arm joints' damping `kd` (computed from the mass matrix, below), the
// ropes' rest lengths `rope_m` (finger, scoop) and the soft objects' inverse weights.
std::string Generate(const WorldSpec& spec, const arm::RobotModel& robot,
                     const arm::JointVector& kd, const std::array<double, 2>& rope_m,
                     const std::map<std::string, double>& object_invweight = {}) {
  const Cell cell = MakeCell(spec, robot);
  std::ostringstream x;
  WriteHeader(x, cell);
  WriteDefaults(x, cell);
  x << ScoopBevelAsset(spec.hand, spec.hand_physics) << "  <worldbody>\n"
    << "    <light name=\"top\" pos=\"0.6 0 2.5\" dir=\"0 0 -1\" directional=\"true\" "
       "castshadow=\"true\"/>\n";
  WriteTable(x, spec.scene.table);
  WriteRobot(x, cell, kd);
  WriteObjects(x, spec, object_invweight);
  x << "  </worldbody>\n";
  WriteContactExcludes(x, spec);
  WriteTendons(x, spec, rope_m);
  WriteActuators(x, robot.joints());
  WriteSensors(x);
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace

std::string BuildMjcf(const WorldSpec& spec, const arm::RobotModel& robot) {
  ValidateSpec(spec, robot);
  // Compiled once first: the joints' damping (the servo's D term, implicit in MuJoCo's
  // integrator) needs the mass matrix at q_initial, the ropes their length at rest.
  const std::string first = Generate(spec, robot, arm::JointVector::Zero(), {10.0, 10.0});
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(CompileMjcf(first), mj_deleteModel);
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  const int j1 = mj_name2id(m.get(), mjOBJ_JOINT, robot.joints()[0].name.c_str());
  for (int i = 0; i < arm::kNumJoints; ++i) d->qpos[m->jnt_qposadr[j1 + i]] = spec.q_initial_rad[i];
  d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, names::kScoopHinge)]] =
      spec.hand_physics.scoop_rest_rad;
  mj_forward(m.get(), d.get());
  std::vector<mjtNum> M(static_cast<size_t>(m->nv) * m->nv);
  mj_fullM(m.get(), M.data(), d->qM);
  arm::JointVector kd;
  for (int i = 0; i < arm::kNumJoints; ++i) {
    const int dof = m->jnt_dofadr[j1 + i];
    const double inertia = M[static_cast<size_t>(dof) * m->nv + dof];  // includes armature
    kd[i] = 2 * spec.arm_servo.damping_ratio * std::sqrt(spec.arm_servo.kp_nm_per_rad[i] * inertia);
  }
  const std::array<double, 2> rope = {
      d->ten_length[mj_name2id(m.get(), mjOBJ_TENDON, names::kFingerTendon)],
      d->ten_length[mj_name2id(m.get(), mjOBJ_TENDON, names::kScoopTendon)]};
  // The soft objects' bodies' inverse weights, which scale their contacts' stiffness.
  std::map<std::string, double> invweight;
  for (size_t i = 0; i < spec.scene.objects.size(); ++i) {
    if (!spec.catalog.Get(spec.scene.objects[i].object).soft) continue;
    const std::string root = ObjectBody(static_cast<int>(i));
    for (int b = 1; b < m->nbody; ++b) {
      const char* name = mj_id2name(m.get(), mjOBJ_BODY, b);
      if (name == nullptr || m->body_rootid[b] != mj_name2id(m.get(), mjOBJ_BODY, root.c_str()))
        continue;
      invweight[name] = m->body_invweight0[2 * b];
    }
  }
  return Generate(spec, robot, kd, rope, invweight);
}

mjModel* CompileMjcf(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kFile = "ssg_cell.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(xml.size())) != 0)
    throw SimError("MuJoCo: cannot create the in-memory MJCF file");
  const int idx = mj_findFileVFS(vfs.get(), kFile);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1024] = {0};
  mjModel* m = mj_loadXML(kFile, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw SimError(std::string("MuJoCo refused the generated MJCF: ") + error);
  return m;
}

}  // namespace ssg::sim::internal
