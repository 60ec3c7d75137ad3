#pragma once

// A component under test without transport: its inputs are fed and its outputs
// collected in this thread, on a clock the test advances (Drake's FixValue then Eval).
// No DDS domain, no executor thread, no timeouts: a plugin's logic is tested as plain
// code. Keep a few tests per plugin over DDS as well (plugin_test.h), for what only the
// bus shows (QoS, matching, several processes).
//
//   ComponentHarness h(SSG_GRIPPER_PLUGIN, "ssg.gripper.ssg");
//   h.parameters().Set("backend", std::string("topics"));
//   std::vector<int> states;
//   h.OnOutput<ssg_msgs_GripperMotorStatus>("status", [&](const auto& m) { ... });
//   h.Start();
//   h.Feed("command", command_msg);
//   h.AdvanceBy(0.5);  // runs the periodics due, 1 kHz = 500 calls
//
// Periodics run as the executor runs them on the simulation clock: the first at
// activation + period, then every period, each call at its own time.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/framework/dds.h"
#include "ssg/test_support/plugin_test.h"

namespace ssg::test_support {

class ComponentHarness final : public ComponentHost {
 public:
  /// Plugin `id` from the real `library` (as a deployment loads it).
  ComponentHarness(const std::string& library, const std::string& id,
                   const std::string& name = "dut")
      : ComponentHarness(MakePlugin(library, id), name) {}

  explicit ComponentHarness(std::unique_ptr<Component> component, const std::string& name = "dut")
      : component_(std::move(component)) {
    component_->AttachHost(this, name);
  }

  ComponentHarness(const ComponentHarness&) = delete;
  ComponentHarness& operator=(const ComponentHarness&) = delete;

  Component& component() { return *component_; }
  ParameterSet& parameters() { return component_->mutable_parameters(); }

  /// Calls `fn` with every sample the component publishes on `output` (valid during
  /// the call only, as a DDS callback's). Set before Start or at any time after.
  template <typename T>
  void OnOutput(const std::string& output, std::function<void(const T&)> fn) {
    OutputBase& port = Port<OutputBase, T>(output, PortDirection::kOutput);
    auto previous = std::make_shared<std::function<void(const void*)>>(captures_[output]);
    captures_[output] = [previous, fn](const void* sample) {
      if (*previous) (*previous)(sample);
      fn(*static_cast<const T*>(sample));
    };
    port.set_capture(captures_[output]);
  }

  /// Configure (the deployment's parameters set by now), then OnActivate at `t0_ns`;
  /// every output not watched with OnOutput is captured and counted only.
  void Start(int64_t t0_ns = 0) {
    now_ns_ = t0_ns;
    for (const auto& port : component_->ports()) {
      if (port->direction() != PortDirection::kOutput) continue;
      auto& out = static_cast<OutputBase&>(*port);
      if (captures_.count(port->name()) == 0) out.set_capture([](const void*) {});
    }
    component_->Configure();
    component_->OnActivate();
    timers_.clear();
    for (const auto& p : component_->periodics()) {
      const auto period = static_cast<int64_t>(1e9 / p.rate_hz);
      timers_.push_back({&p, period, now_ns_ + period});
    }
    started_ = true;
  }

  /// Delivers `msg` to input `input` now, as the executor would.
  template <typename T>
  void Feed(const std::string& input, const T& msg) {
    auto& port = Port<InputBase, T>(input, PortDirection::kInput);
    port.Dispatch(&msg, SampleInfo{now_ns_, now_ns_});
  }

  /// Runs every periodic due up to and including `t_ns`, in time order (a tie in
  /// declaration order), the clock at each call's time; then the clock reads `t_ns`.
  void AdvanceTo(int64_t t_ns) {
    if (!started_) throw std::logic_error("ComponentHarness: AdvanceTo before Start");
    for (;;) {
      Timer* next = nullptr;
      for (Timer& t : timers_) {
        if (t.next_ns <= t_ns && (next == nullptr || t.next_ns < next->next_ns)) next = &t;
      }
      if (next == nullptr || shutdown_requested_) break;
      now_ns_ = next->next_ns;
      next->next_ns += next->period_ns;
      next->periodic->fn();
    }
    now_ns_ = std::max(now_ns_, t_ns);
  }
  void AdvanceBy(double seconds) { AdvanceTo(now_ns_ + static_cast<int64_t>(seconds * 1e9)); }

  /// Samples published on `output` so far.
  uint64_t published(const std::string& output) const {
    return static_cast<const OutputBase&>(FindPort(output, PortDirection::kOutput)).published();
  }

  bool shutdown_requested() const { return shutdown_requested_; }
  int exit_code() const { return exit_code_; }
  const std::string& shutdown_reason() const { return shutdown_reason_; }

  // ComponentHost.
  int64_t NowNs() const override { return now_ns_; }
  void RequestShutdown(const Component&, int exit_code, const std::string& reason) const override {
    shutdown_requested_ = true;
    exit_code_ = exit_code;
    shutdown_reason_ = reason;
  }
  uint64_t MissedDeadlines(const Component&) const override { return 0; }

 private:
  struct Timer {
    const Component::Periodic* periodic;
    int64_t period_ns;
    int64_t next_ns;
  };

  PortBase& FindPort(const std::string& name, PortDirection direction) const {
    PortBase* port = component_->FindPort(name);
    if (port == nullptr || port->direction() != direction) {
      std::string known;
      for (const auto& p : component_->ports()) {
        if (p->direction() == direction) known += (known.empty() ? "" : ", ") + p->name();
      }
      throw std::invalid_argument(
          "ComponentHarness: no " +
          std::string(direction == PortDirection::kInput ? "input" : "output") + " named '" + name +
          "'; the component's: " + known);
    }
    return *port;
  }

  template <typename Base, typename T>
  Base& Port(const std::string& name, PortDirection direction) {
    PortBase& port = FindPort(name, direction);
    if (port.descriptor() != dds::MessageTraits<T>::descriptor()) {
      throw std::invalid_argument("ComponentHarness: port '" + name + "' carries " +
                                  port.type_name() + ", not " +
                                  dds::MessageTraits<T>::descriptor()->m_typename);
    }
    return static_cast<Base&>(port);
  }

  std::unique_ptr<Component> component_;
  std::map<std::string, std::function<void(const void*)>> captures_;
  std::vector<Timer> timers_;
  int64_t now_ns_ = 0;
  bool started_ = false;
  mutable bool shutdown_requested_ = false;
  mutable int exit_code_ = 0;
  mutable std::string shutdown_reason_;
};

}  // namespace ssg::test_support
