#pragma once

// What the selector plugins' tests share: RunInHarness feeds detections to the plugin
// in a ComponentHarness (no transport); RunSelector runs it over DDS between a source of
// DetectedObjects and a sink of GraspConfiguration in one ssg::Executor.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ssg/framework/dds.h"
#include "ssg/framework/executor.h"
#include "ssg/msgs/types.h"
#include "ssg/test_support/component_harness.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::selector::testing {

using ::ssg::test_support::TestDomain;
using ::ssg::test_support::UniqueTopic;

inline ssg_msgs_OrientedBox Box(uint32_t id, double w, double l, double h) {
  ssg_msgs_OrientedBox b{};
  b.id = id;
  b.pose.orientation.w = 1.0;
  b.pose.position_m = {0.6, 0.1, 0.5 * h};
  b.w_m = w;
  b.l_m = l;
  b.h_m = h;
  return b;
}

struct Received {
  uint32_t object_id;
  std::string name;
  std::string frame_id;
  double theta_left_rad, theta_right_rad, alpha_rad;
  ssg_msgs_Vector3 approach_axis, closure_direction;
};

inline Received ToReceived(const ssg_msgs_GraspConfiguration& m) {
  return {m.object_id,      m.name ? m.name : "", m.header.frame_id ? m.header.frame_id : "",
          m.theta_left_rad, m.theta_right_rad,    m.alignment_angle_rad,
          m.approach_axis,  m.closure_direction};
}

/// Starts `h` (its parameters set by now) and feeds it each of `detections` in turn,
/// in frame "base" as ObjectsSource publishes them; returns every configuration it
/// published.
inline std::vector<Received> RunInHarness(
    test_support::ComponentHarness& h, std::vector<std::vector<ssg_msgs_OrientedBox>> detections) {
  // Shared, as the harness keeps the callback after this returns.
  auto got = std::make_shared<std::vector<Received>>();
  h.OnOutput<ssg_msgs_GraspConfiguration>(
      "config", [got](const ssg_msgs_GraspConfiguration& m) { got->push_back(ToReceived(m)); });
  h.Start();
  const std::string frame = "base";
  for (auto& objects : detections) {
    ssg_msgs_DetectedObjects msg{};
    dds::Borrow(msg.header.frame_id, frame);
    dds::Borrow(msg.objects, objects);
    h.Feed("objects", msg);
  }
  return *got;
}

// Publishes each of `detections` once its reader is matched, one per tick.
class ObjectsSource final : public Component {
 public:
  explicit ObjectsSource(std::vector<std::vector<ssg_msgs_OrientedBox>> detections)
      : detections_(std::move(detections)) {
    out_ = &DeclareOutput<ssg_msgs_DetectedObjects>("out", Qos::Reliable(10));
    DeclarePeriodic("publish", 50.0, [this] { Tick(); });
  }

 private:
  void Tick() {
    if (next_ >= detections_.size() || out_->matched_readers() < 1) return;
    ssg_msgs_DetectedObjects msg{};
    dds::Borrow(msg.header.frame_id, frame_);
    dds::Borrow(msg.objects, detections_[next_]);
    out_->Publish(msg);
    ++next_;
  }
  Output<ssg_msgs_DetectedObjects>* out_;
  std::vector<std::vector<ssg_msgs_OrientedBox>> detections_;
  size_t next_ = 0;
  std::string frame_ = "base";
};

// Collects configurations; stops the process once `expect` arrived.
class ConfigSink final : public Component {
 public:
  explicit ConfigSink(size_t expect) : expect_(expect) {
    DeclareInput<ssg_msgs_GraspConfiguration>(
        "in", Qos::Reliable(10), [this](const ssg_msgs_GraspConfiguration& m, const SampleInfo&) {
          got.push_back(ToReceived(m));
          if (got.size() >= expect_) RequestShutdown(0, "all configurations received");
        });
  }
  std::vector<Received> got;

 private:
  size_t expect_;
};

// Runs `plugin` between a source and a sink; returns what the sink got. The run stops
// when `expect` configurations arrived, or after `timeout_s`.
inline std::vector<Received> RunSelector(std::unique_ptr<Component> plugin, const std::string& id,
                                         std::vector<std::vector<ssg_msgs_OrientedBox>> detections,
                                         size_t expect, double timeout_s = 8.0) {
  Executor::Options o;
  o.process_name = "test";
  o.domain_id = TestDomain();
  o.run_for_s = timeout_s;
  Executor ex(o);
  auto src = std::make_unique<ObjectsSource>(std::move(detections));
  src->FindPort("out")->set_topic(UniqueTopic("objects"));
  plugin->FindPort("objects")->set_topic(UniqueTopic("objects"));
  plugin->FindPort("config")->set_topic(UniqueTopic("config"));
  auto sink = std::make_unique<ConfigSink>(expect);
  sink->FindPort("in")->set_topic(UniqueTopic("config"));
  ConfigSink* s = sink.get();
  ex.Add(std::move(src), "source", "test.objects_source");
  ex.Add(std::move(plugin), "selector", id);
  ex.Add(std::move(sink), "sink", "test.config_sink");
  EXPECT_EQ(ex.Run(), 0);
  for (const auto& st : ex.stats()) EXPECT_FALSE(st.failed) << st.name << ": " << st.failure;
  return s->got;
}

}  // namespace ssg::selector::testing
