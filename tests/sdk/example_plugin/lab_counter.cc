// lab.util.counter: counts the Blob samples it receives and reports the rate.
#include <ssg/framework/registry.h>

namespace lab {

class Counter final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "counts samples and reports their rate";

  // Each parameter once: the field, its default, and in Describe its unit, range and
  // meaning. The framework declares them and fills the struct before OnConfigure.
  struct Params {
    double report_period_s = 1.0;
    int64_t stop_after = 0;
    template <typename Archive>
    void Describe(Archive* a) {
      a->Visit("report_period_s", &report_period_s, {"s", 0.1, 60.0, "how often to print the rate"});
      a->Visit("stop_after", &stop_after, {"", 0, {}, "stop the process after this many samples"});
    }
  };

  Counter() {
    DeclareInput<ssg_core_Blob>("in", ssg::Qos::Reliable(),
                                [this](const ssg_core_Blob&, const ssg::SampleInfo&) { ++count_; });
    DeclareParams("", &p_);
  }

  void OnConfigure() override {
    DeclarePeriodic("report", 1.0 / p_.report_period_s, [this] {
      Info("{} samples, {:.1f} Hz", count_, (count_ - last_) / p_.report_period_s);
      last_ = count_;
      if (p_.stop_after > 0 && count_ >= p_.stop_after) RequestShutdown(0, "counted enough");
    });
  }

 private:
  Params p_;
  int64_t count_ = 0;
  int64_t last_ = 0;
};

}  // namespace lab

SSG_REGISTER_PLUGINS(registry) { registry.Add<lab::Counter>("lab.util.counter"); }
