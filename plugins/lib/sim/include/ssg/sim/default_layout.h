#pragma once

// The arrangement `ssg sim` and `ssg.sim.mujoco` use when no scene file is given.
// Header-only (a few lines of arithmetic) so that the CLI and the plugin share it
// without another library.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ssg/perception/object_catalog.h"
#include "ssg/sim/world.h"

namespace ssg::sim {

/// How DefaultLayout packs the objects (base frame, m).
struct LayoutOptions {
  double near_x_m = 0.45;     ///< near edge of the first row (q_home's tool hangs at 0.4 m)
  double half_width_m = 0.55;  ///< rows stay within |y| <= this (the table is +-0.6 m)
  double reach_m = 0.85;      ///< every object centre within this of the base z axis
  double gap_m = 0.04;        ///< free space between footprints, along and across rows
};

/// Every catalog entry once, resting on `table`, separated, in front of the robot:
/// rows across the robot (along base y), each row centred on y = 0, the first row's near
/// edge at near_x_m, later rows behind it. Objects keep catalog order; each lies with
/// its longer side along base x (yaw pi/2 when l > w), which keeps rows short enough to
/// stay within reach. Footprints (axis-aligned after the yaw) are gap_m apart, every
/// centre within reach_m of the base axis, every footprint on the table. Deterministic.
/// Throws SimError when the catalog is empty or does not fit, naming the first object
/// left over.
inline perception::Scene DefaultLayout(const perception::ObjectCatalog& catalog,
                                       const perception::TableSpec& table = {},
                                       const LayoutOptions& options = {}) {
  struct Item {
    const perception::ObjectSpec* spec;
    double dx, dy, yaw;  // footprint along base x and y after the yaw
  };
  const auto& objects = catalog.objects();
  if (objects.empty()) throw SimError("the object catalog is empty: nothing to lay out");
  const double table_far_x = table.center_xy_m.x() + table.size_xy_m.x() / 2;
  const double half_width =
      std::min(options.half_width_m, table.size_xy_m.y() / 2 - std::abs(table.center_xy_m.y()));
  const double g = options.gap_m;

  // Centres of `row` whose near edge is at x0, or an empty vector if it does not fit.
  auto place = [&](const std::vector<Item>& row, double x0, std::vector<Eigen::Vector2d>* out) {
    double total = -g;
    for (const Item& it : row) total += it.dy + g;
    if (total > 2 * half_width) return false;
    out->clear();
    double y = -total / 2;
    for (const Item& it : row) {
      const Eigen::Vector2d c(x0 + it.dx / 2, y + it.dy / 2);
      if (c.norm() > options.reach_m || x0 + it.dx > table_far_x) return false;
      out->push_back(c);
      y += it.dy + g;
    }
    return true;
  };

  perception::Scene scene;
  scene.table = table;
  std::vector<Item> row;
  std::vector<Eigen::Vector2d> centres;
  double x0 = std::max(options.near_x_m, table.center_xy_m.x() - table.size_xy_m.x() / 2 + g);
  auto flush = [&] {
    place(row, x0, &centres);
    double depth = 0;
    for (size_t i = 0; i < row.size(); ++i) {
      perception::PlacedObject p;
      p.object = row[i].spec->name;
      p.x_m = centres[i].x();
      p.y_m = centres[i].y();
      p.yaw_rad = row[i].yaw;
      scene.objects.push_back(p);
      depth = std::max(depth, row[i].dx);
    }
    x0 += depth + g;
    row.clear();
  };
  for (const perception::ObjectSpec& spec : objects) {
    const bool turn = spec.size_m.y() > spec.size_m.x();
    const Item item{&spec, turn ? spec.size_m.y() : spec.size_m.x(),
                    turn ? spec.size_m.x() : spec.size_m.y(), turn ? M_PI / 2 : 0.0};
    row.push_back(item);
    if (place(row, x0, &centres)) continue;
    row.pop_back();
    if (!row.empty()) flush();
    row.push_back(item);
    if (!place(row, x0, &centres)) {
      throw SimError("the default layout has no room for '" + spec.name + "' (object " +
                     std::to_string(scene.objects.size() + 1) + " of " +
                     std::to_string(objects.size()) + ") within " +
                     std::to_string(options.reach_m) +
                     " m of the robot: give a scene file (--scene, docs/formats.md)");
    }
  }
  flush();
  return scene;
}

}  // namespace ssg::sim
