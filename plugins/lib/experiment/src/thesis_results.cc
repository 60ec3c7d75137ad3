#include "ssg/experiment/thesis_results.h"

namespace ssg::experiment {

const std::vector<ThesisObject>& ThesisObjects() {
  // Table 4.1 (ID, object, weight, w x l x h, configuration) and Table 5.1 (Succ C2,
  // Succ C3, Scoop C2, Scoop C3, in %). The second poses (box_upright, C3;
  // water_bottle_upright, C2) are the table's "1, 3" and "1, 2" lines, with their box
  // stood up as data/objects/thesis.yaml does; Table 5.1's "Box" and "Water Bottle" rows
  // are those poses (the C2/C3 trials).
  static const std::vector<ThesisObject> kObjects = {
      {"apple", 1, "Apple", 60, 7.5, 7.5, 6.3, "C1", {}, {}, {}, {}},
      {"banana", 2, "Banana", 48, 3.5, 18.5, 3.3, "C1", {}, {}, {}, {}},
      {"box", 3, "Box", 63, 14, 18, 5.1, "C1", {}, {}, {}, {}},
      {"cbox", 4, "CBox", 300, 6.5, 6.5, 5.7, "C1", {}, {}, {}, {}},
      {"red_box", 5, "Red Box", 61, 5.7, 12.6, 15.9, "C3", 100, 100, 90, 90},
      {"blue_box", 6, "Blue Box", 93, 7.4, 15.3, 12.5, "C3", 60, 80, 67, 87},
      {"orange_box", 7, "Orange Box", 118, 4.4, 22.5, 28.5, "C3", 0, 20, 0, 50},
      {"pasta_pack", 8, "Pasta Pack", 510, 6.5, 11.4, 18.2, "C2", 90, 70, 89, 71},
      {"plastic_bottle", 9, "Plastic Bottle", 43, 9, 9, 34.2, "C2", 100, 100, 90, 70},
      {"spray_bottle", 10, "Spray Bottle", 94, 5, 5, 18.5, "C2", 100, 0, 80, 0},
      {"candy_tube", 11, "Candy Tube", 12, 3.6, 3.6, 22.8, "C2", 70, 20, 57, 0},
      {"teddy_bear", 12, "Teddy Bear", 134, 20, 22, 17.3, "C3", 60, 80, 50, 78},
      {"water_bottle", 13, "Water Bottle", 127, 7.2, 23.7, 7.2, "C1", {}, {}, {}, {}},
      {"box_upright", 3, "Box", 63, 5.1, 18, 14, "C3", 80, 100, 37, 60},
      {"water_bottle_upright", 13, "Water Bottle", 127, 7.2, 7.2, 23.7, "C2", 100, 100, 80, 60},
  };
  return kObjects;
}

const ThesisObject* FindThesisObject(const std::string& catalog_name) {
  for (const ThesisObject& o : ThesisObjects())
    if (o.catalog_name == catalog_name) return &o;
  return nullptr;
}

ThesisHeadline ThesisHeadlineFigures() { return {}; }

}  // namespace ssg::experiment
