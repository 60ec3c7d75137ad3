#include "trial_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "ssg/framework/error.h"
#include "ssg/framework/registry.h"
#include "ssg/msgs/views.h"

namespace ssg::util {
namespace {

// Ground truth comes at up to 1 kHz of simulated time; the outcome is published a few
// periods after the state it describes was sent: a second of history is plenty.
constexpr size_t kHistory = 1000;

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<int>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

template <typename Archive>
void TrialRecorder::Params::Describe(Archive* a) {
  a->Visit("joint_speed_period_s", &joint_speed_period_s,
           {"s", 0.0, 10.0,
            "record the fastest joint's speed (joint_states) this often in simulated time; 0 = "
            "not at all"});
  a->Visit("object", &object,
           {"ground-truth object to report (catalog name); empty = every object"});
  a->Visit("out_file", &out_file,
           {"append the JSON line to this file; empty = print it in the log"});
  a->Visit("stop_on_outcome", &stop_on_outcome,
           {"stop the process (exit code 0) once the line is written"});
}

TrialRecorder::TrialRecorder() {
  outcome_in_ = &DeclareInput<msgs::TaskOutcome>(
      "outcome", Qos::Latched(),
      [this](const msgs::TaskOutcome& m, const SampleInfo&) { OnOutcome(m); });
  DeclareInput<msgs::ObjectStates>(
      "object_states", Qos::Reliable(100),
      [this](const msgs::ObjectStates& m, const SampleInfo&) { OnObjectStates(m); });
  DeclareOptionalInput<msgs::TaskStatus>(
      "task_status", Qos::Reliable(50),
      [this](const msgs::TaskStatus& m, const SampleInfo&) { OnStatus(m); });
  DeclareOptionalInput<msgs::ControllerStatus>(
      "controller_status", Qos::Reliable(64),
      [this](const msgs::ControllerStatus& m, const SampleInfo&) { OnControllerStatus(m); });
  DeclareOptionalInput<msgs::JointState>(
      "joint_states", Qos::Sensor(),
      [this](const msgs::JointState& m, const SampleInfo&) { OnJointState(m); });
  DeclareParams("", &p_);
}

void TrialRecorder::OnConfigure() {
  if (!p_.out_file.empty()) {
    std::ofstream probe(p_.out_file, std::ios::app);
    if (!probe) {
      throw ParameterError(fmt::format(
          "ssg.util.trial_recorder: parameter 'out_file': cannot open '{}' for appending",
          p_.out_file));
    }
  }
}

void TrialRecorder::OnObjectStates(const msgs::ObjectStates& m) {
  States s;
  s.stamp_ns = m.header.stamp_ns;
  for (const msgs::ObjectState& o : msgs::View(m.objects)) {
    const std::string name = msgs::Text(o.name);
    if (!p_.object.empty() && name != p_.object) continue;
    s.objects.push_back(Pose{
        name,
        {o.pose.position_m.x, o.pose.position_m.y, o.pose.position_m.z},
        {o.pose.orientation.x, o.pose.orientation.y, o.pose.orientation.z, o.pose.orientation.w},
        o.touches_scoop,
        o.touches_fingers,
        o.touches_table});
  }
  states_.push_back(std::move(s));
  if (states_.size() > kHistory) states_.pop_front();
}

void TrialRecorder::OnStatus(const msgs::TaskStatus& m) {
  statuses_.push_back(
      fmt::format("{}|{:.3f}|{}", m.attempt, m.header.stamp_ns * 1e-9, msgs::Text(m.detail)));
}

void TrialRecorder::OnControllerStatus(const msgs::ControllerStatus& m) {
  if (static_cast<int>(m.phase) == last_phase_) return;
  last_phase_ = static_cast<int>(m.phase);
  controller_phases_.push_back(fmt::format("{:.3f}|{}|{}", m.header.stamp_ns * 1e-9,
                                           msgs::ToString(m.phase), msgs::Text(m.detail)));
}

void TrialRecorder::OnJointState(const msgs::JointState& m) {
  const auto velocity = msgs::View(m.velocity_radps);
  if (p_.joint_speed_period_s <= 0 || velocity.empty() || m.header.stamp_ns < next_speed_ns_) {
    return;
  }
  double speed = 0;
  for (double qd : velocity) speed = std::max(speed, std::abs(qd));
  joint_speeds_.emplace_back(m.header.stamp_ns * 1e-9, speed);
  next_speed_ns_ = m.header.stamp_ns + static_cast<int64_t>(p_.joint_speed_period_s * 1e9);
}

std::string TrialRecorder::Tail() const {
  std::string out = "\"statuses\": [";
  for (size_t i = 0; i < statuses_.size(); ++i) {
    out += (i == 0 ? "" : ", ") + JsonString(statuses_[i]);
  }
  out += "]";
  if (!controller_phases_.empty()) {
    out += ", \"controller_phases\": [";
    for (size_t i = 0; i < controller_phases_.size(); ++i) {
      out += (i == 0 ? "" : ", ") + JsonString(controller_phases_[i]);
    }
    out += "]";
  }
  if (p_.joint_speed_period_s > 0) {
    out += ", \"joint_speeds\": [";
    for (size_t i = 0; i < joint_speeds_.size(); ++i) {
      out += fmt::format("{}[{:.3f}, {:.6g}]", i == 0 ? "" : ", ", joint_speeds_[i].first,
                         joint_speeds_[i].second);
    }
    out += "]";
  }
  return out;
}

void TrialRecorder::OnOutcome(const msgs::TaskOutcome& m) {
  if (written_) return;
  // The latest ground truth at or before the outcome's simulated time: the state the
  // task's verdict was about, whatever the delivery order across processes.
  const States* at = nullptr;
  for (const States& s : states_) {
    if (s.stamp_ns <= m.header.stamp_ns) at = &s;
  }
  std::string objects = "[";
  if (at != nullptr) {
    for (size_t i = 0; i < at->objects.size(); ++i) {
      const Pose& p = at->objects[i];
      objects += fmt::format(
          "{}{{\"name\": {}, \"position_m\": [{:.17g}, {:.17g}, {:.17g}], "
          "\"orientation_xyzw\": [{:.17g}, {:.17g}, {:.17g}, {:.17g}], \"touches_scoop\": {}, "
          "\"touches_fingers\": {}, \"touches_table\": {}}}",
          i == 0 ? "" : ", ", JsonString(p.name), p.position_m[0], p.position_m[1], p.position_m[2],
          p.orientation_xyzw[0], p.orientation_xyzw[1], p.orientation_xyzw[2],
          p.orientation_xyzw[3], p.touches_scoop, p.touches_fingers, p.touches_table);
    }
  }
  objects += "]";
  Write(fmt::format(
      "{{\"outcome\": true, \"success\": {}, \"failure\": {}, \"detail\": {}, \"attempts\": {}, "
      "\"config\": {}, \"outcome_stamp_ns\": {}, \"objects_stamp_ns\": {}, \"objects\": {}, "
      "{}}}",
      m.success, JsonString(msgs::Text(m.failure)), JsonString(msgs::Text(m.detail)), m.attempts,
      JsonString(msgs::Text(m.config)), m.header.stamp_ns, at != nullptr ? at->stamp_ns : -1,
      objects, Tail()));
  if (p_.stop_on_outcome) RequestShutdown(0, "trial recorded");
}

void TrialRecorder::OnDeactivate() {
  if (written_) return;
  // The outcome may be in the reader already: the run is being stopped around it.
  outcome_in_->Poll();
  if (written_) return;
  Write(fmt::format("{{\"outcome\": false, {}}}", Tail()));
}

void TrialRecorder::Write(const std::string& json) {
  written_ = true;
  if (p_.out_file.empty()) {
    Info("trial: {}", json);
    return;
  }
  std::ofstream f(p_.out_file, std::ios::app);
  f << json << "\n";
  if (!f) Warn("cannot write to '{}'", p_.out_file);
}

}  // namespace ssg::util

SSG_REGISTER_PLUGINS(registry) {
  registry.Add<ssg::util::TrialRecorder>("ssg.util.trial_recorder");
}
