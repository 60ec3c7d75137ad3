#include "ssg/arm/scene.h"

namespace ssg::arm {

std::vector<EnvironmentBox> MakeScene(const SceneOptions& o, const std::vector<ObjectBox>& objects,
                                      int target) {
  std::vector<EnvironmentBox> boxes;
  EnvironmentBox table;
  table.name = "table";
  table.size_m = Eigen::Vector3d(o.table_length_m, o.table_width_m, o.table_thickness_m);
  table.X_base_box.translation() = Eigen::Vector3d(o.table_x_min_m + o.table_length_m / 2, 0,
                                                   o.table_height_m - o.table_thickness_m / 2);
  boxes.push_back(table);
  EnvironmentBox stand;
  stand.name = "camera_stand";
  stand.size_m = o.camera_stand_size_m;
  stand.X_base_box.translation() =
      o.camera_stand_position_m + Eigen::Vector3d(0, 0, o.camera_stand_size_m.z() / 2);
  boxes.push_back(stand);
  for (size_t i = 0; i < objects.size(); ++i) {
    const bool is_target = static_cast<int>(i) == target;
    const double margin = is_target ? o.target_margin_m : o.obstacle_margin_m;
    EnvironmentBox b;
    b.name = is_target ? "target" : "object_" + std::to_string(i);
    b.X_base_box = objects[i].X_base_object;
    // Grown on the sides and the top only: the bottom stays on the table.
    b.size_m = objects[i].size_m + Eigen::Vector3d(2 * margin, 2 * margin, margin);
    b.X_base_box.translation() += b.X_base_box.linear() * Eigen::Vector3d(0, 0, margin / 2);
    boxes.push_back(b);
  }
  return boxes;
}

ObjectBox ObjectOnTable(double x, double y, double yaw, double w, double l, double h,
                        double table_height_m) {
  ObjectBox b;
  b.X_base_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  b.X_base_object.translation() = Eigen::Vector3d(x, y, table_height_m + h / 2);
  b.size_m = Eigen::Vector3d(w, l, h);
  return b;
}

JointVector HomePosition() { return (JointVector() << 0, 0, 0, -1.69, 0, 1.46, 0.76).finished(); }
JointVector FinalPosition() {
  return (JointVector() << 0, -0.34, 0, -1.97, 0, 1.0, 0.76).finished();
}

}  // namespace ssg::arm
