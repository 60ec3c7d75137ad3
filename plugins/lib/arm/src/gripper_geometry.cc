#include "ssg/arm/gripper_geometry.h"

#ifdef SSG_ARM_HAVE_HAND
#include "ssg/hand/hand_model.h"
#endif

namespace ssg::arm {
namespace {

struct Dimensions {
  double wrist_width_m, wrist_height_m, wrist_depth_m, scoop_width_m, scoop_length_m;
  double mid_plane_x_m;  // the hand's centre plane in {H} (docs/hand.md)
};

Dimensions GetDimensions() {
#ifdef SSG_ARM_HAVE_HAND
  const ssg::hand::HandGeometry g;
  return {g.wrist_width_m, g.wrist_height_m, g.wrist_depth_m,
          g.scoop_width_m, g.scoop_length_m, g.mid_plane_x_m};
#else
  // Thesis Table 3.1 and the hand model's identified mid-plane, used only when the hand
  // library is not built.
  return {0.130, 0.105, 0.085, 0.101, 0.070, 0.032};
#endif
}

// Not in Table 3.1: a 3 mm plate, as measured on the printed scoop.
constexpr double kScoopThicknessM = 0.003;

}  // namespace

std::vector<Shape> GripperShapes() {
  const Dimensions d = GetDimensions();
  Shape wrist;
  wrist.name = "gripper_wrist";
  wrist.type = Shape::Type::kBox;
  wrist.size_m = Eigen::Vector3d(d.wrist_width_m, d.wrist_depth_m, d.wrist_height_m);
  wrist.X_body_shape.translation() =
      Eigen::Vector3d(d.mid_plane_x_m, -d.wrist_depth_m / 2, d.wrist_height_m / 2);
  Shape scoop;
  scoop.name = "gripper_scoop";
  scoop.type = Shape::Type::kBox;
  scoop.size_m = Eigen::Vector3d(d.scoop_width_m, d.scoop_length_m, kScoopThicknessM);
  scoop.X_body_shape.translation() =
      Eigen::Vector3d(d.mid_plane_x_m, d.scoop_length_m / 2, -kScoopThicknessM / 2);
  return {wrist, scoop};
}

double GripperWristDepth() { return GetDimensions().wrist_depth_m; }
double GripperMidPlaneX() { return GetDimensions().mid_plane_x_m; }

}  // namespace ssg::arm
