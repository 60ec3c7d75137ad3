#include "bench_payload.h"

#include "ssg/framework/error.h"

namespace ssg::bench {

const std::vector<PayloadCase>& PayloadCases() {
  static const std::vector<PayloadCase> kCases = {
      {"12B", MessageKind::kBlob, 12},
      {"1KiB", MessageKind::kBlob, 1024},
      {"cloud_512x424", MessageKind::kPointCloud, 3 * 512 * 424 * sizeof(float), 512, 424},
  };
  return kCases;
}

const char* MessageKindName(MessageKind kind) {
  return kind == MessageKind::kBlob ? "blob" : "cloud";
}

MessageKind ParseMessageKind(const std::string& name) {
  if (name == "blob") return MessageKind::kBlob;
  if (name == "cloud") return MessageKind::kPointCloud;
  throw Error("unknown message kind '" + name + "': use blob or cloud");
}

}  // namespace ssg::bench
