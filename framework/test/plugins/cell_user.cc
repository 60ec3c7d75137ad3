// ssg.test.cell_user: a component with two cell quantities and one of its own, declared
// from a parameter struct, for the deployment's cell tests. Not installed.
#include "ssg/framework/registry.h"

namespace {

struct CellUserParams {
  double table_height_m = -0.02;
  std::vector<double> table_normal{0, 0, 1};
  double gain = 1.0;
  template <typename A>
  void Describe(A* a) {
    a->Visit("table_height_m", &table_height_m, ssg::CellQuantity({"m", -2.0, 2.0, "table top"}));
    a->Visit("table_normal", &table_normal, ssg::CellQuantity({"", -1.0, 1.0, "table normal"}));
    a->Visit("gain", &gain, {"", 0.0, 10.0, "a gain of its own"});
  }
};

class CellUser final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "declares cell quantities (tests only)";
  CellUser() { DeclareParams("", &p_); }

 private:
  CellUserParams p_;
};

}  // namespace

SSG_REGISTER_PLUGINS(registry) { registry.Add<CellUser>("ssg.test.cell_user"); }
