// ssg.test.faulty: a component that throws where it is told to, for the executor's
// failure-policy tests. Not installed.
#include "ssg/framework/registry.h"

namespace {

class Faulty final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "throws in the hook named by throw_in (tests only)";

  Faulty() {
    DeclareString("throw_in", "none", {"none", "configure", "activate", "callback", "periodic"},
                  "where to throw");
    DeclareInput<ssg_core_Blob>("in", ssg::Qos::Reliable(), [this](const ssg_core_Blob&, const ssg::SampleInfo&) {
      ++received_;
      if (where_ == "callback") throw std::runtime_error("injected fault in callback");
    });
    DeclareOptionalInput<ssg_core_Blob>("aux", ssg::Qos::Reliable(),
                                        [](const ssg_core_Blob&, const ssg::SampleInfo&) {});
  }
  void OnConfigure() override {
    where_ = parameters().GetString("throw_in");
    if (where_ == "configure") throw std::runtime_error("injected fault in configure");
    DeclarePeriodic("tick", 100.0, [this] {
      if (where_ == "periodic") throw std::runtime_error("injected fault in periodic");
    });
  }
  void OnActivate() override {
    if (where_ == "activate") throw std::runtime_error("injected fault in activate");
  }

 private:
  std::string where_;
  int received_ = 0;
};

}  // namespace

SSG_REGISTER_PLUGINS(registry) { registry.Add<Faulty>("ssg.test.faulty"); }
