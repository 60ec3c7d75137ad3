#pragma once

// A small RAII layer over Cyclone DDS's C API (Debian ships no C++ binding):
// entities are deleted with their owner, errors become DdsError with the call and
// the entity named. Every participant is created through Domain, which applies the
// framework's own Cyclone configuration (loopback only unless a deployment says
// otherwise): no code path creates a participant on Cyclone's default configuration.

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "ssg/framework/error.h"
#include "ssg/framework/qos.h"

namespace ssg::dds {

/// Which network the DDS domain may use. The default is loopback only.
struct NetworkConfig {
  /// Interface names Cyclone may send on ("lo", "eth0", "veth-a"...).
  std::vector<std::string> interfaces{"lo"};
  /// Unicast discovery peers (addresses or host names); with loopback, 127.0.0.1.
  std::vector<std::string> peers;
  /// Multicast discovery and data; off by default (unicast to the peers instead).
  bool allow_multicast = false;
  /// Highest participant index for unicast discovery: processes per machine and domain.
  int max_participants = 100;
  /// [s] how long the other processes wait, after the last sign of life of this
  /// process's participant, before they drop it and its endpoints (Cyclone's
  /// Discovery/LeaseDuration): how long a killed process stays "matched".
  double lease_duration_s = 10.0;

  bool operator==(const NetworkConfig& o) const {
    return interfaces == o.interfaces && peers == o.peers && allow_multicast == o.allow_multicast &&
           max_participants == o.max_participants && lease_duration_s == o.lease_duration_s;
  }
};

/// The Cyclone XML configuration for `net` (Domain id="any").
std::string MakeCycloneConfig(const NetworkConfig& net);

/// Throws ssg::Error if an interface does not exist on this machine or a value is
/// out of range; `where` prefixes the message (e.g. "deploy.yaml:4").
void CheckNetworkConfig(const NetworkConfig& net, const std::string& where);

/// Throws DdsError "<what> failed: <Cyclone's reason>" when rc < 0.
dds_return_t Check(dds_return_t rc, const std::string& what);

/// Owns one Cyclone entity handle; dds_delete on destruction. Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : handle_(o.handle_) { o.handle_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = o.handle_;
      o.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

/// A DDS domain of this process, created with the framework's configuration.
/// One per domain id per process; Acquire returns the existing one when the
/// configuration matches and throws when a different one is asked for.
class Domain {
 public:
  static std::shared_ptr<Domain> Acquire(uint32_t domain_id, const NetworkConfig& net);
  ~Domain();
  uint32_t id() const { return id_; }
  const NetworkConfig& network() const { return net_; }

 private:
  Domain(uint32_t id, NetworkConfig net, dds_entity_t handle);
  uint32_t id_;
  NetworkConfig net_;
  dds_entity_t handle_;
};

/// A participant on a Domain.
class Participant {
 public:
  Participant(uint32_t domain_id, const NetworkConfig& net = {});
  dds_entity_t get() const { return entity_.get(); }
  uint32_t domain_id() const { return domain_->id(); }

 private:
  std::shared_ptr<Domain> domain_;
  Entity entity_;
};

/// Owns a dds_qos_t converted from ssg::Qos.
class QosHandle {
 public:
  explicit QosHandle(const Qos& qos);
  ~QosHandle();
  QosHandle(const QosHandle&) = delete;
  QosHandle& operator=(const QosHandle&) = delete;
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// Creates (or finds) a topic. Throws DdsError naming the topic and type.
Entity CreateTopic(const Participant& p, const dds_topic_descriptor_t* desc,
                   const std::string& name);

/// Creates a writer / reader on `topic` with `qos` and an optional listener.
Entity CreateWriter(const Participant& p, dds_entity_t topic, const Qos& qos,
                    const dds_listener_t* listener = nullptr);
Entity CreateReader(const Participant& p, dds_entity_t topic, const Qos& qos,
                    const dds_listener_t* listener = nullptr);

/// Topic names: [A-Za-z_][A-Za-z0-9_/]* (no leading '/'); empty string if valid,
/// otherwise why not.
std::string CheckTopicName(const std::string& name);

/// Maps an IDL-generated C struct to its topic descriptor:
/// SSG_DDS_MESSAGE(ssg_msgs_Wrench) after including the generated header.
template <typename T>
struct MessageTraits;

#define SSG_DDS_MESSAGE(CType)                                                  \
  template <>                                                                   \
  struct ssg::dds::MessageTraits<CType> {                                       \
    static const dds_topic_descriptor_t* descriptor() { return &CType##_desc; } \
  }

/// Points a generated sequence at `data` without copying; the sequence does not own
/// it (_release false), so `data` must outlive the write.
template <typename Seq, typename Elem>
void Borrow(Seq& seq, Elem* data, size_t n) {
  seq._buffer = data;
  seq._length = static_cast<uint32_t>(n);
  seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}
template <typename Seq, typename Vec, typename = std::enable_if_t<!std::is_pointer_v<Seq>>>
void Borrow(Seq& seq, Vec& v) {
  Borrow(seq, v.data(), v.size());
}
/// Points a generated string field at `s` without copying; `s` must outlive the write.
inline void Borrow(char*& field, const std::string& s) { field = const_cast<char*>(s.c_str()); }

}  // namespace ssg::dds

#include "ssg/core.h"
SSG_DDS_MESSAGE(ssg_core_Header);
SSG_DDS_MESSAGE(ssg_core_Clock);
SSG_DDS_MESSAGE(ssg_core_ClockAck);
SSG_DDS_MESSAGE(ssg_core_Blob);
