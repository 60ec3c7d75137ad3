#include "ssg/perception/object_catalog.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace ssg::perception {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path + ": cannot open file (does it exist and is it readable?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FormatError(source + ": not valid YAML: " + e.what());
  }
}

// Builds "file: entry 'x' (#3): field 'size_m': what" messages.
struct Where {
  std::string source;
  std::string entry;
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw FormatError(source + ": " + entry + ": field '" + field + "': " + what);
  }
};

double ReadNumber(const YAML::Node& n, const Where& w, const std::string& field) {
  if (!n || !n.IsScalar()) w.Fail(field, "missing or not a number");
  try {
    double v = n.as<double>();
    if (!std::isfinite(v)) w.Fail(field, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    w.Fail(field, "'" + n.Scalar() + "' is not a number");
  }
}

double ReadPositive(const YAML::Node& n, const Where& w, const std::string& field) {
  double v = ReadNumber(n, w, field);
  if (v <= 0) w.Fail(field, "must be > 0, got " + std::to_string(v));
  return v;
}

std::vector<double> ReadList(const YAML::Node& n, const Where& w, const std::string& field,
                             size_t size) {
  if (!n || !n.IsSequence() || n.size() != size) {
    w.Fail(field, "must be a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> v;
  for (size_t i = 0; i < size; ++i) v.push_back(ReadNumber(n[i], w, field));
  return v;
}

std::string ReadString(const YAML::Node& n, const Where& w, const std::string& field) {
  if (!n || !n.IsScalar() || n.Scalar().empty()) w.Fail(field, "missing or not a string");
  return n.Scalar();
}

void CheckKeys(const YAML::Node& n, const Where& w, const std::set<std::string>& allowed) {
  for (const auto& kv : n) {
    std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      w.Fail(key, "unknown field (allowed: " + list + ")");
    }
  }
}

Shape ParseShape(const std::string& s, const Where& w) {
  if (s == "box") return Shape::kBox;
  if (s == "cylinder") return Shape::kCylinder;
  if (s == "sphere") return Shape::kSphere;
  if (s == "capsule") return Shape::kCapsule;
  if (s == "ellipsoid") return Shape::kEllipsoid;
  w.Fail("shape", "'" + s + "' is not one of box, cylinder, sphere, capsule, ellipsoid");
}

bool IsSnakeCase(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace

const char* ShapeName(Shape shape) {
  switch (shape) {
    case Shape::kBox:
      return "box";
    case Shape::kCylinder:
      return "cylinder";
    case Shape::kSphere:
      return "sphere";
    case Shape::kCapsule:
      return "capsule";
    case Shape::kEllipsoid:
      return "ellipsoid";
  }
  return "unknown";
}

ObjectCatalog ObjectCatalog::Load(const std::string& path) { return Parse(ReadFile(path), path); }

ObjectCatalog ObjectCatalog::Parse(const std::string& yaml_text, const std::string& source) {
  YAML::Node root = ParseYaml(yaml_text, source);
  if (!root.IsMap() || !root["objects"] || !root["objects"].IsSequence()) {
    throw FormatError(source + ": expected a map with a list 'objects'");
  }
  ObjectCatalog catalog;
  const YAML::Node list = root["objects"];
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    Where w{source, "entry #" + std::to_string(i + 1)};
    if (!e.IsMap()) w.Fail("-", "an entry must be a map");
    ObjectSpec spec;
    spec.name = ReadString(e["name"], w, "name");
    w.entry = "entry #" + std::to_string(i + 1) + " '" + spec.name + "'";
    if (!IsSnakeCase(spec.name)) w.Fail("name", "must be snake_case ([a-z][a-z0-9_]*)");
    if (catalog.index_.count(spec.name)) w.Fail("name", "duplicate name");
    CheckKeys(e, w, {"name", "shape", "size_m", "axis", "mass_kg", "friction", "note"});
    spec.shape = ParseShape(ReadString(e["shape"], w, "shape"), w);
    std::vector<double> s = ReadList(e["size_m"], w, "size_m", 3);
    for (double v : s) {
      if (v <= 0) w.Fail("size_m", "every side must be > 0");
    }
    spec.size_m = Eigen::Vector3d(s[0], s[1], s[2]);
    if (spec.size_m[0] > spec.size_m[1] + 1e-9) {
      w.Fail("size_m", "w must be <= l (w is the shorter side on the table)");
    }
    const bool axial = spec.shape == Shape::kCylinder || spec.shape == Shape::kCapsule;
    if (axial) {
      std::string a = ReadString(e["axis"], w, "axis");
      if (a == "w")
        spec.axis = 0;
      else if (a == "l")
        spec.axis = 1;
      else if (a == "h")
        spec.axis = 2;
      else
        w.Fail("axis", "'" + a + "' is not one of w, l, h");
      if (spec.shape == Shape::kCapsule) {
        double r = 0.0;
        for (int k = 0; k < 3; ++k) {
          if (k != spec.axis) r += 0.25 * spec.size_m[k];
        }
        if (spec.size_m[spec.axis] < 2 * r) {
          w.Fail("size_m", "a capsule must be at least as long as it is wide along its axis");
        }
      }
    } else if (e["axis"]) {
      w.Fail("axis", std::string("only cylinders and capsules have an axis, this is a ") +
                         ShapeName(spec.shape));
    }
    if (spec.shape == Shape::kSphere &&
        (std::abs(s[0] - s[1]) > 1e-6 || std::abs(s[0] - s[2]) > 1e-6)) {
      w.Fail("size_m", "a sphere needs three equal sides (use an ellipsoid)");
    }
    spec.mass_kg = ReadPositive(e["mass_kg"], w, "mass_kg");
    if (e["friction"]) {
      double f = ReadNumber(e["friction"], w, "friction");
      if (f < 0) w.Fail("friction", "must be >= 0");
      spec.friction = f;
    }
    catalog.index_[spec.name] = catalog.objects_.size();
    catalog.objects_.push_back(spec);
  }
  if (catalog.objects_.empty()) throw FormatError(source + ": 'objects' is empty");
  return catalog;
}

const ObjectSpec& ObjectCatalog::Get(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) {
    std::string known;
    for (const auto& o : objects_) known += (known.empty() ? "" : ", ") + o.name;
    throw std::out_of_range("no object '" + name + "' in the catalog (known: " + known + ")");
  }
  return objects_[it->second];
}

Scene Scene::Load(const std::string& path, const ObjectCatalog& catalog) {
  return Parse(ReadFile(path), path, catalog);
}

Scene Scene::Parse(const std::string& yaml_text, const std::string& source,
                   const ObjectCatalog& catalog) {
  YAML::Node root = ParseYaml(yaml_text, source);
  if (!root.IsMap()) throw FormatError(source + ": expected a map with 'table' and 'objects'");
  Scene scene;
  if (const YAML::Node t = root["table"]) {
    Where w{source, "table"};
    if (!t.IsMap()) w.Fail("-", "must be a map");
    CheckKeys(t, w, {"top_z_m", "thickness_m", "center_xy_m", "size_xy_m"});
    if (t["top_z_m"]) scene.table.top_z_m = ReadNumber(t["top_z_m"], w, "top_z_m");
    if (t["thickness_m"])
      scene.table.thickness_m = ReadPositive(t["thickness_m"], w, "thickness_m");
    if (t["center_xy_m"]) {
      auto v = ReadList(t["center_xy_m"], w, "center_xy_m", 2);
      scene.table.center_xy_m = {v[0], v[1]};
    }
    if (t["size_xy_m"]) {
      auto v = ReadList(t["size_xy_m"], w, "size_xy_m", 2);
      if (v[0] <= 0 || v[1] <= 0) w.Fail("size_xy_m", "both sides must be > 0");
      scene.table.size_xy_m = {v[0], v[1]};
    }
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "table" && key != "objects") {
      throw FormatError(source + ": unknown top-level field '" + key +
                        "' (allowed: table, objects)");
    }
  }
  if (const YAML::Node list = root["objects"]) {
    if (!list.IsSequence()) throw FormatError(source + ": 'objects' must be a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node e = list[i];
      Where w{source, "object #" + std::to_string(i + 1)};
      if (!e.IsMap()) w.Fail("-", "an entry must be a map");
      CheckKeys(e, w, {"object", "x_m", "y_m", "yaw_rad", "lift_m"});
      PlacedObject p;
      p.object = ReadString(e["object"], w, "object");
      w.entry += " '" + p.object + "'";
      if (!catalog.Has(p.object)) w.Fail("object", "not in the object catalog");
      p.x_m = ReadNumber(e["x_m"], w, "x_m");
      p.y_m = ReadNumber(e["y_m"], w, "y_m");
      if (e["yaw_rad"]) p.yaw_rad = ReadNumber(e["yaw_rad"], w, "yaw_rad");
      if (e["lift_m"]) {
        p.lift_m = ReadNumber(e["lift_m"], w, "lift_m");
        if (p.lift_m < 0) w.Fail("lift_m", "must be >= 0 (objects cannot sink into the table)");
      }
      scene.objects.push_back(p);
    }
  }
  return scene;
}

}  // namespace ssg::perception
