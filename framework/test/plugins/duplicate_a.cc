// Registers ssg.test.duplicate, as duplicate_b.cc does: the loader must refuse the second.
#include "ssg/framework/registry.h"

namespace {
class DuplicateA final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "first of two libraries with the same id";
};
}  // namespace

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<DuplicateA>("ssg.test.duplicate");
  registry.Add<DuplicateA>("ssg.test.duplicate");  // identical re-registration: a no-op
}
