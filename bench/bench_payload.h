#pragma once

// Payloads, topics and QoS shared by both ends of the pub/sub benchmark, so that the
// raw Cyclone variant and the framework variant send byte-for-byte the same samples
// with the same QoS.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ssg/framework/dds.h"
#include "ssg/framework/qos.h"
#include "ssg/msgs/types.h"

namespace ssg::bench {

/// The message type of a case: an opaque Blob or a point cloud.
enum class MessageKind { kBlob, kPointCloud };

struct PayloadCase {
  std::string name;  ///< "12B", "1KiB", "cloud_512x424": the last part of the benchmark name
  MessageKind kind;
  size_t bytes;         ///< payload bytes: Blob.data or PointCloud.xyz_m
  uint32_t width = 0;   ///< cloud only
  uint32_t height = 0;  ///< cloud only
};

/// 12 B and 1 KiB Blobs, and a 512x424 cloud (3 * 512 * 424 floats = 2,605,056 B).
const std::vector<PayloadCase>& PayloadCases();

const char* MessageKindName(MessageKind kind);  ///< "blob", "cloud"
/// Throws ssg::Error on an unknown name.
MessageKind ParseMessageKind(const std::string& name);

/// Topics of one benchmark run; `prefix` is unique per run ("bench/lat_raw_sp_12B_r3").
inline std::string PingTopic(const std::string& prefix) { return prefix + "/ping"; }
inline std::string PongTopic(const std::string& prefix) { return prefix + "/pong"; }
inline std::string DataTopic(const std::string& prefix) { return prefix + "/data"; }
inline std::string AckTopic(const std::string& prefix) { return prefix + "/ack"; }

/// Ping-pong: reliable, keep last 10 (the framework's default for Output ports).
inline Qos LatencyQos() { return Qos::Reliable(10); }
/// Throughput data: reliable, keep all, so that no sample is lost and the writer is
/// paced by Cyclone's flow control.
inline Qos DataQos() { return Qos::Reliable(0); }
/// The sink's acknowledgements (tiny Blobs).
inline Qos AckQos() { return Qos::Reliable(10); }

/// A throughput sample marked this way (header.frame_id "m") asks the sink for an
/// acknowledgement: a Blob with header.seq = the marked sample's seq and
/// header.stamp_ns = samples received so far.
inline bool IsMarked(const ssg_core_Header& h) {
  return h.frame_id != nullptr && h.frame_id[0] == 'm';
}
inline void SetMark(ssg_core_Header& h, bool marked) {
  static char kMarked[] = "m";
  static char kPlain[] = "";
  h.frame_id = marked ? kMarked : kPlain;
}

/// A message of type T whose payload is owned here and borrowed by the message (no
/// copy on write): the sender side of every benchmark.
template <typename T>
class OwnedMessage;

template <>
class OwnedMessage<ssg_core_Blob> {
 public:
  explicit OwnedMessage(const PayloadCase& c) : data_(c.bytes) {
    for (size_t i = 0; i < data_.size(); ++i) data_[i] = static_cast<uint8_t>(i);
    SetMark(msg_.header, false);
    dds::Borrow(msg_.data, data_);
  }
  OwnedMessage(const OwnedMessage&) = delete;
  OwnedMessage& operator=(const OwnedMessage&) = delete;
  ssg_core_Blob& msg() { return msg_; }

 private:
  std::vector<uint8_t> data_;
  ssg_core_Blob msg_{};
};

template <>
class OwnedMessage<ssg_msgs_PointCloud> {
 public:
  explicit OwnedMessage(const PayloadCase& c) : xyz_(c.bytes / sizeof(float)) {
    for (size_t i = 0; i < xyz_.size(); ++i) xyz_[i] = 0.001f * static_cast<float>(i % 4096);
    SetMark(msg_.header, false);
    msg_.width = c.width;
    msg_.height = c.height;
    dds::Borrow(msg_.xyz_m, xyz_);
  }
  OwnedMessage(const OwnedMessage&) = delete;
  OwnedMessage& operator=(const OwnedMessage&) = delete;
  ssg_msgs_PointCloud& msg() { return msg_; }

 private:
  std::vector<float> xyz_;
  ssg_msgs_PointCloud msg_{};
};

}  // namespace ssg::bench
