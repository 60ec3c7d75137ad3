#include "ssg/framework/component.h"

#include <algorithm>

#include <regex>

namespace ssg {

const char* PluginKindName(PluginKind kind) {
  switch (kind) {
    case PluginKind::kSensor: return "sensor";
    case PluginKind::kSegmenter: return "segmenter";
    case PluginKind::kConfigSelector: return "config_selector";
    case PluginKind::kPlanner: return "planner";
    case PluginKind::kController: return "controller";
    case PluginKind::kGripper: return "gripper";
    case PluginKind::kSimulator: return "simulator";
    case PluginKind::kTask: return "task";
    case PluginKind::kUtility: return "utility";
  }
  return "?";
}

void Component::Configure() {
  for (const auto& load : param_loaders_) load();
  OnConfigure();
}

void OutputBase::WriteRaw(const void* sample) {
  if (capture_) {
    capture_(sample);
    ++published_;
    return;
  }
  if (entity_ <= 0) {
    throw DdsError("output '" + name_ + "' published before the component was activated");
  }
  // The message is built only on failure: on the hot path it would cost ~10 % of a
  // small write (bench/README.md, finding 2).
  const dds_return_t rc = dds_write(entity_, sample);
  if (rc < 0) dds::Check(rc, "publishing on topic '" + topic_ + "'");
  ++published_;
}

size_t InputBase::Poll() {
  if (entity_ <= 0) return 0;
  // The executor's batch size (executor.cc DrainInput).
  constexpr int kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  size_t dispatched = 0;
  for (;;) {
    samples[0] = nullptr;
    const dds_return_t n = dds_take(entity_, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    const int64_t now = (host_ != nullptr && *host_ != nullptr) ? (*host_)->NowNs() : 0;
    try {
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        Dispatch(samples[i], SampleInfo{infos[i].source_timestamp, now});
        ++dispatched;
      }
    } catch (...) {
      dds_return_loan(entity_, samples, n);
      throw;
    }
    dds_return_loan(entity_, samples, n);
    if (n < kBatch) break;
  }
  return dispatched;
}

int InputBase::matched_writers() const {
  if (entity_ <= 0) return 0;
  dds_subscription_matched_status_t st;
  if (dds_get_subscription_matched_status(entity_, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

std::vector<uint64_t> InputBase::matched_writer_ids() const {
  std::vector<uint64_t> ids;
  if (entity_ <= 0) return ids;
  dds_instance_handle_t h[256];
  const dds_return_t n = dds_get_matched_publications(entity_, h, 256);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 256); ++i) ids.push_back(h[i]);
  return ids;
}

int OutputBase::matched_readers() const {
  if (entity_ <= 0) return 0;
  dds_publication_matched_status_t st;
  if (dds_get_publication_matched_status(entity_, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

std::vector<uint64_t> OutputBase::matched_reader_ids() const {
  std::vector<uint64_t> ids;
  if (entity_ <= 0) return ids;
  dds_instance_handle_t h[256];
  const dds_return_t n = dds_get_matched_subscriptions(entity_, h, 256);
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 256); ++i) ids.push_back(h[i]);
  return ids;
}

bool OutputBase::WaitForAcks(double timeout_s) const {
  if (entity_ <= 0) return false;
  return dds_wait_for_acks(entity_, static_cast<dds_duration_t>(timeout_s * 1e9)) == DDS_RETCODE_OK;
}

PortBase* Component::FindPort(const std::string& name) const {
  for (const auto& p : ports_) {
    if (p->name() == name) return p.get();
  }
  return nullptr;
}

void Component::AttachHost(const ComponentHost* host, std::string name) {
  host_ = host;
  name_ = std::move(name);
}

void Component::AddPort(std::unique_ptr<PortBase> port) {
  static const std::regex kName("[a-z][a-z0-9_]*");
  if (!std::regex_match(port->name(), kName)) {
    throw Error("port name '" + port->name() +
                "' is not valid: use lower case letters, digits and '_', starting with a letter");
  }
  if (FindPort(port->name()) != nullptr) {
    throw Error("port '" + port->name() + "' is declared twice");
  }
  ports_.push_back(std::move(port));
}

namespace {
ParamSpec NumberSpec(const std::string& name, ParamType type, ParamValue def,
                     std::optional<double> min, std::optional<double> max,
                     const std::string& unit, const std::string& description) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.default_value = std::move(def);
  s.min = min;
  s.max = max;
  s.unit = unit;
  s.description = description;
  return s;
}
}  // namespace

void Component::DeclareDouble(const std::string& name, double def, std::optional<double> min,
                              std::optional<double> max, const std::string& unit,
                              const std::string& description) {
  params_.Declare(NumberSpec(name, ParamType::kDouble, def, min, max, unit, description));
}

void Component::DeclareInt(const std::string& name, int64_t def, std::optional<double> min,
                           std::optional<double> max, const std::string& unit,
                           const std::string& description) {
  params_.Declare(NumberSpec(name, ParamType::kInt, def, min, max, unit, description));
}

void Component::DeclareBool(const std::string& name, bool def, const std::string& description) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::kBool;
  s.default_value = def;
  s.description = description;
  params_.Declare(std::move(s));
}

void Component::DeclareString(const std::string& name, const std::string& def,
                              std::vector<std::string> choices, const std::string& description) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::kString;
  s.default_value = def;
  s.choices = std::move(choices);
  s.description = description;
  params_.Declare(std::move(s));
}

void Component::DeclareDoubleList(const std::string& name, std::vector<double> def,
                                  std::optional<size_t> size, const std::string& unit,
                                  const std::string& description) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::kDoubleList;
  s.default_value = std::move(def);
  s.list_size = size;
  s.unit = unit;
  s.description = description;
  params_.Declare(std::move(s));
}

void Component::DeclarePeriodic(const std::string& name, double rate_hz,
                                std::function<void()> fn) {
  if (!(rate_hz > 0.0) || rate_hz > 100000.0) {
    throw Error("periodic '" + name + "' has rate " + std::to_string(rate_hz) +
                " Hz: allowed (0, 100000] Hz");
  }
  periodics_.push_back(Periodic{name, rate_hz, std::move(fn)});
}

int64_t Component::NowNs() const {
  if (host_ == nullptr) throw Error("component '" + name_ + "' read the clock before it was attached");
  return host_->NowNs();
}

void Component::RequestShutdown(int exit_code, const std::string& reason) {
  if (host_ != nullptr) host_->RequestShutdown(*this, exit_code, reason);
}

uint64_t Component::missed_deadlines() const {
  return host_ == nullptr ? 0 : host_->MissedDeadlines(*this);
}

}  // namespace ssg
