#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ssg/arm/collision_world.h"
#include "ssg/arm/pre_grasp.h"
#include "ssg/param_fields.h"

namespace ssg::arm {

/// The fixed part of the workcell and the margins given to the objects.
struct SceneOptions {
  /// [m] table top in {base}: 2 cm below the base (thesis section 3.3.1, as
  /// data/scenes/*.yaml).
  double table_height_m = -0.02;
  /// [m] table top extent: x from table_x_min_m, y centred on the base. The scenes' table
  /// spans x 0.2..1.2 m; the planner's starts under the robot, so that the arm never
  /// dips below the table level next to its mount either.
  double table_x_min_m = -0.3;
  double table_length_m = 1.5;
  double table_width_m = 1.2;
  double table_thickness_m = 0.04;
  /// The camera stand: a pole under the Kinect, which sits 1.42 m in front of the base
  /// and 0.66 m up (section 3.3.1, ssg.sensor.sim_depth's default pose).
  Eigen::Vector3d camera_stand_position_m{1.42, 0.0, -1.0};  ///< centre of its foot
  Eigen::Vector3d camera_stand_size_m{0.06, 0.06, 1.70};
  /// [m] the target's box grows by this much: small, so that the scoop's edge, 3 cm
  /// from its side at the pre-grasp (section 3.3.2), stays clear of it.
  double target_margin_m = 0.005;
  /// [m] the other objects grow by this much (multi-object scenes, section 5.2).
  double obstacle_margin_m = 0.02;

  /// The fields a deployment sets: the table's extent and the camera stand are the
  /// cell's.
  template <typename Archive>
  void Describe(Archive* a) {
    a->Visit("table_height_m", &table_height_m,
             CellQuantity({"m", -1.0, 1.0, "table top in the base frame"}));
    a->Visit("target_margin_m", &target_margin_m, {"m", 0.0, 0.05, "growth of the target's box"});
    a->Visit("obstacle_margin_m", &obstacle_margin_m,
             {"m", 0.0, 0.2, "growth of the other objects' boxes"});
  }
};

/// The table, the camera stand and the objects as environment boxes; `target` indexes
/// `objects` (-1: none).
std::vector<EnvironmentBox> MakeScene(const SceneOptions& options,
                                      const std::vector<ObjectBox>& objects, int target);

/// An object resting on the table at (x, y) with yaw about z and sides w, l, h.
ObjectBox ObjectOnTable(double x_m, double y_m, double yaw_rad, double w_m, double l_m, double h_m,
                        double table_height_m = -0.02);

/// The thesis's poses (section 3.3.2).
JointVector HomePosition();
JointVector FinalPosition();

}  // namespace ssg::arm
