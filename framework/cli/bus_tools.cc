// ssg topics and ssg echo: look at the bus through Cyclone's built-in discovery topics.
#include <csignal>
#include <cstring>
#include <iostream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ssg/framework/clock.h"
#include "ssg/framework/dds.h"
#include "ssg/framework/type_registry.h"
#include "ssg/msgs/types.h"

namespace ssg::cli {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

void InstallStopHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

dds::NetworkConfig NetworkOf(const BusOptions& bus) {
  dds::NetworkConfig net;
  net.interfaces = bus.interfaces;
  net.peers = bus.peers;
  dds::CheckNetworkConfig(net, "command line");
  return net;
}

struct TopicInfo {
  std::string type;
  std::set<std::string> writers;  // endpoint GUIDs
  std::set<std::string> readers;
  dds_reliability_kind_t writer_reliability = DDS_RELIABILITY_BEST_EFFORT;
};

std::string GuidString(const dds_guid_t& g) {
  std::string s;
  for (unsigned char b : g.v) s += fmt::format("{:02x}", b);
  return s;
}

// Collects what the discovery readers have seen, skipping this tool's own endpoints.
class Discovery {
 public:
  explicit Discovery(const dds::Participant& p) {
    dds_guid_t self;
    dds::Check(dds_get_guid(p.get(), &self), "reading the participant GUID");
    self_ = GuidString(self);
    pub_ = dds::Entity(dds::Check(dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                  "creating the publication discovery reader"));
    sub_ = dds::Entity(dds::Check(dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                                  "creating the subscription discovery reader"));
  }

  void Poll(std::map<std::string, TopicInfo>& topics) {
    Drain(pub_.get(), topics, true);
    Drain(sub_.get(), topics, false);
  }

 private:
  void Drain(dds_entity_t reader, std::map<std::string, TopicInfo>& topics, bool is_writer) {
    void* samples[32];
    dds_sample_info_t infos[32];
    for (;;) {
      samples[0] = nullptr;
      dds_return_t n = dds_take(reader, samples, infos, 32, 32);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        auto* ep = static_cast<dds_builtintopic_endpoint_t*>(samples[i]);
        if (!infos[i].valid_data) {
          // Disposed: the endpoint left. The key is still valid in an invalid sample.
          std::string key = GuidString(ep->key);
          for (auto& [name, t] : topics) (is_writer ? t.writers : t.readers).erase(key);
          continue;
        }
        if (GuidString(ep->participant_key) == self_) continue;
        TopicInfo& t = topics[ep->topic_name];
        t.type = ep->type_name;
        (is_writer ? t.writers : t.readers).insert(GuidString(ep->key));
        if (is_writer && ep->qos != nullptr) {
          dds_reliability_kind_t kind;
          dds_duration_t blocking;
          if (dds_qget_reliability(ep->qos, &kind, &blocking)) t.writer_reliability = kind;
        }
      }
      dds_return_loan(reader, samples, n);
    }
  }

  std::string self_;
  dds::Entity pub_;
  dds::Entity sub_;
};

void SleepMs(int ms) { dds_sleepfor(DDS_MSECS(ms)); }

}  // namespace

int Topics(const BusOptions& bus, double duration_s, bool json) {
  msgs::RegisterTypes(TypeRegistry::Global());
  InstallStopHandlers();
  dds::Participant participant(static_cast<uint32_t>(bus.domain), NetworkOf(bus));
  Discovery discovery(participant);
  std::map<std::string, TopicInfo> topics;

  // Half the time to discover, then count samples of every known-type topic for the rest.
  const int64_t start = Clock::MonotonicNowNs();
  const int64_t end = start + static_cast<int64_t>(duration_s * 1e9);
  const int64_t count_from = start + static_cast<int64_t>(duration_s * 0.4e9);
  struct Counter {
    dds::Entity topic;
    dds::Entity reader;
    uint64_t n = 0;
    int64_t since = 0;
  };
  std::map<std::string, Counter> counters;
  while (!g_stop.load() && Clock::MonotonicNowNs() < end) {
    discovery.Poll(topics);
    int64_t now = Clock::MonotonicNowNs();
    if (now >= count_from) {
      for (const auto& [name, t] : topics) {
        if (counters.count(name) || t.writers.empty()) continue;
        const MessageTypeInfo* ti = TypeRegistry::Global().Find(t.type);
        if (ti == nullptr) continue;
        Counter c;
        try {
          c.topic = dds::CreateTopic(participant, ti->descriptor, name);
          c.reader = dds::CreateReader(participant, c.topic.get(), Qos::Sensor());
        } catch (const Error&) {
          continue;
        }
        c.since = now;
        counters.emplace(name, std::move(c));
      }
      for (auto& [name, c] : counters) {
        void* samples[64];
        dds_sample_info_t infos[64];
        for (;;) {
          samples[0] = nullptr;
          dds_return_t n = dds_take(c.reader.get(), samples, infos, 64, 64);
          if (n <= 0) break;
          for (dds_return_t i = 0; i < n; ++i) c.n += infos[i].valid_data ? 1 : 0;
          dds_return_loan(c.reader.get(), samples, n);
        }
      }
    }
    SleepMs(20);
  }
  discovery.Poll(topics);

  const int64_t now = Clock::MonotonicNowNs();
  nlohmann::json out = nlohmann::json::array();
  if (!json) std::cout << fmt::format("{:<32} {:<32} {:>7} {:>7} {:>9}\n", "TOPIC", "TYPE", "WRITERS", "READERS", "RATE_HZ");
  for (const auto& [name, t] : topics) {
    if (t.writers.empty() && t.readers.empty()) continue;
    double rate = -1;
    if (auto it = counters.find(name); it != counters.end() && now > it->second.since) {
      rate = static_cast<double>(it->second.n) / (static_cast<double>(now - it->second.since) * 1e-9);
    }
    if (json) {
      nlohmann::json e = {{"topic", name}, {"type", t.type}, {"writers", t.writers.size()},
                          {"readers", t.readers.size()}};
      e["rate_hz"] = rate >= 0 ? nlohmann::json(rate) : nlohmann::json(nullptr);
      out.push_back(e);
    } else {
      std::cout << fmt::format("{:<32} {:<32} {:>7} {:>7} {:>9}\n", name, t.type, t.writers.size(),
                               t.readers.size(), rate >= 0 ? fmt::format("{:.1f}", rate) : "-");
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
  return 0;
}

int Echo(const BusOptions& bus, const std::string& topic, int count, double timeout_s, bool full) {
  msgs::RegisterTypes(TypeRegistry::Global());
  std::string why = dds::CheckTopicName(topic);
  if (!why.empty()) throw Error(why);
  InstallStopHandlers();
  dds::Participant participant(static_cast<uint32_t>(bus.domain), NetworkOf(bus));
  Discovery discovery(participant);
  std::map<std::string, TopicInfo> topics;
  const int64_t deadline = timeout_s > 0 ? Clock::MonotonicNowNs() + static_cast<int64_t>(timeout_s * 1e9) : INT64_MAX;

  // The type comes from discovery: wait for a writer (or reader) of the topic.
  while (!g_stop.load()) {
    discovery.Poll(topics);
    auto it = topics.find(topic);
    if (it != topics.end() && !it->second.writers.empty()) break;
    if (Clock::MonotonicNowNs() > deadline) {
      std::cerr << fmt::format("ssg echo: no writer of topic '{}' appeared on domain {} within {} s\n", topic,
                               bus.domain, timeout_s);
      return 1;
    }
    SleepMs(20);
  }
  if (g_stop.load()) return 0;
  const TopicInfo& info = topics[topic];
  const MessageTypeInfo* ti = TypeRegistry::Global().Find(info.type);
  if (ti == nullptr) {
    std::cerr << fmt::format("ssg echo: topic '{}' has type {}, which this tool does not know\n", topic, info.type);
    return 1;
  }
  dds::Entity t = dds::CreateTopic(participant, ti->descriptor, topic);
  Qos q = info.writer_reliability == DDS_RELIABILITY_RELIABLE ? Qos::Reliable(100) : Qos::Sensor();
  dds::Entity reader = dds::CreateReader(participant, t.get(), q);
  int printed = 0;
  while (!g_stop.load() && (count == 0 || printed < count)) {
    if (Clock::MonotonicNowNs() > deadline) break;
    void* samples[16];
    dds_sample_info_t infos[16];
    samples[0] = nullptr;
    dds_return_t n = dds_take(reader.get(), samples, infos, 16, 16);
    if (n <= 0) {
      SleepMs(5);
      continue;
    }
    for (dds_return_t i = 0; i < n && (count == 0 || printed < count); ++i) {
      if (!infos[i].valid_data) continue;
      std::cout << ti->to_json(samples[i], full) << "\n";
      ++printed;
    }
    std::cout.flush();
    dds_return_loan(reader.get(), samples, n);
  }
  if (count > 0 && printed < count) {
    std::cerr << fmt::format("ssg echo: {} of {} samples before the timeout\n", printed, count);
    return 1;
  }
  return 0;
}

}  // namespace ssg::cli
