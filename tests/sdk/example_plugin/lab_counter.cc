// lab.util.counter: counts the Blob samples it receives and reports the rate.
#include <ssg/framework/registry.h>

namespace lab {

class Counter final : public ssg::Component {
 public:
  static constexpr ssg::PluginKind kKind = ssg::PluginKind::kUtility;
  static constexpr const char* kDescription = "counts samples and reports their rate";

  Counter() {
    DeclareInput<ssg_core_Blob>("in", ssg::Qos::Reliable(),
                                [this](const ssg_core_Blob&, const ssg::SampleInfo&) { ++count_; });
    DeclareDouble("report_period_s", 1.0, 0.1, 60.0, "s", "how often to print the rate");
    DeclareInt("stop_after", 0, 0, std::nullopt, "", "stop the process after this many samples");
  }

  void OnConfigure() override {
    const double period = parameters().GetDouble("report_period_s");
    stop_after_ = parameters().GetInt("stop_after");
    DeclarePeriodic("report", 1.0 / period, [this, period] {
      Info("{} samples, {:.1f} Hz", count_, (count_ - last_) / period);
      last_ = count_;
      if (stop_after_ > 0 && count_ >= stop_after_) RequestShutdown(0, "counted enough");
    });
  }

 private:
  int64_t count_ = 0;
  int64_t last_ = 0;
  int64_t stop_after_ = 0;
};

}  // namespace lab

SSG_REGISTER_PLUGINS(registry) { registry.Add<lab::Counter>("lab.util.counter"); }
