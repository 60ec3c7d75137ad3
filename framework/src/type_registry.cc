#include "ssg/framework/type_registry.h"

#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "ssg/framework/dds.h"
#include "ssg/framework/error.h"

namespace ssg {
namespace {

// Insertion order keeps the JSON fields in IDL order, which is what a person reading
// `ssg echo` expects; the default nlohmann::json would sort them alphabetically.
using Json = nlohmann::ordered_json;

// The header declares no lock, and registries are few and touched rarely (start-up,
// plugin loading, tool look-ups), so one lock for all of them is enough. Leaked on
// purpose: a plugin's static destructor may still look types up during exit.
std::mutex& RegistryMutex() {
  static auto* const mutex = new std::mutex;
  return *mutex;
}

// Two descriptors describe the same type when Cyclone would marshal them the same
// way; this holds for copies of one IDL compiled into different libraries.
bool SameDefinition(const dds_topic_descriptor_t& a, const dds_topic_descriptor_t& b) {
  if (&a == &b) return true;
  return a.m_size == b.m_size && a.m_nops == b.m_nops && a.m_nkeys == b.m_nkeys &&
         std::memcmp(a.m_ops, b.m_ops, a.m_nops * sizeof(uint32_t)) == 0;
}

std::string Dump(const Json& j) {
  // Strings come off the wire unchecked; invalid UTF-8 must not make a printer throw.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json HeaderJson(const ssg_core_Header& h) {
  return Json{{"stamp_ns", h.stamp_ns},
              {"frame_id", h.frame_id != nullptr ? h.frame_id : ""},
              {"seq", h.seq}};
}

template <typename T>
MessageTypeInfo MakeInfo(Json (*to_json)(const T&, bool)) {
  MessageTypeInfo info;
  info.descriptor = dds::MessageTraits<T>::descriptor();
  info.to_json = [to_json](const void* sample, bool full) {
    return Dump(to_json(*static_cast<const T*>(sample), full));
  };
  return info;
}

Json HeaderToJson(const ssg_core_Header& h, bool) { return HeaderJson(h); }

Json ClockToJson(const ssg_core_Clock& c, bool) {
  return Json{{"sim_time_ns", c.sim_time_ns}, {"step", c.step}};
}

Json ClockAckToJson(const ssg_core_ClockAck& a, bool) {
  return Json{{"process", a.process != nullptr ? a.process : ""}, {"sim_time_ns", a.sim_time_ns},
              {"step", a.step}};
}

Json BlobToJson(const ssg_core_Blob& b, bool full) {
  // A null buffer with a length is malformed; print it as empty rather than crash.
  const uint32_t size = b.data._buffer != nullptr ? b.data._length : 0;
  Json j{{"header", HeaderJson(b.header)}, {"size", size}};
  if (full) {
    Json data = Json::array();
    for (uint32_t i = 0; i < size; ++i) data.push_back(static_cast<int>(b.data._buffer[i]));
    j["data"] = std::move(data);
  }
  return j;
}

TypeRegistry* MakeGlobal() {
  auto* registry = new TypeRegistry;
  registry->Add(MakeInfo<ssg_core_Header>(&HeaderToJson));
  registry->Add(MakeInfo<ssg_core_Clock>(&ClockToJson));
  registry->Add(MakeInfo<ssg_core_ClockAck>(&ClockAckToJson));
  registry->Add(MakeInfo<ssg_core_Blob>(&BlobToJson));
  return registry;
}

}  // namespace

TypeRegistry& TypeRegistry::Global() {
  // Leaked for the same reason as the mutex: lookups during static destruction.
  static TypeRegistry* const registry = MakeGlobal();
  return *registry;
}

void TypeRegistry::Add(const MessageTypeInfo& info) {
  if (info.descriptor == nullptr || info.descriptor->m_typename == nullptr) {
    throw Error("TypeRegistry::Add: the type has no topic descriptor");
  }
  const std::string name = info.descriptor->m_typename;
  if (!info.to_json) {
    throw Error("TypeRegistry::Add: type '" + name + "' has no JSON printer");
  }
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto it = types_.find(name);
  if (it == types_.end()) {
    types_.emplace(name, info);
    return;
  }
  // Several plugins may register the same message set. The first entry is kept and
  // never replaced, so pointers returned by Find stay valid without holding the lock.
  if (!SameDefinition(*it->second.descriptor, *info.descriptor)) {
    throw Error("TypeRegistry::Add: type '" + name +
                "' is already registered with a different definition; rebuild the "
                "library that registers it against the current IDL");
  }
}

const MessageTypeInfo* TypeRegistry::Find(const std::string& type_name) const {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto it = types_.find(type_name);
  return it != types_.end() ? &it->second : nullptr;
}

std::vector<std::string> TypeRegistry::Names() const {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  names.reserve(types_.size());
  for (const auto& [name, info] : types_) names.push_back(name);
  return names;
}

}  // namespace ssg
