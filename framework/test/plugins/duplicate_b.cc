// Registers ssg.test.duplicate, as duplicate_a.cc does: the loader must refuse the second.
#include "ssg/framework/registry.h"

namespace {
class DuplicateB final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "second of two libraries with the same id";
};
}  // namespace

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<DuplicateB>("ssg.test.duplicate");
}
