#include "relay.h"

#include "ssg/framework/registry.h"

namespace ssg::util {

Relay::Relay() {
  out_ = &DeclareOutput<ssg_core_Blob>("out", Qos::Reliable(100));
  DeclareInput<ssg_core_Blob>("in", Qos::Reliable(100), [this](const ssg_core_Blob& m, const SampleInfo&) {
    // Write, not Publish: the source's seq and stamp go on unchanged.
    out_->Write(m);
  });
}

void Relay::OnDeactivate() { Info("forwarded {} samples to topic '{}'", out_->published(), out_->topic()); }

}  // namespace ssg::util

SSG_REGISTER_PLUGINS(registry) { registry.Add<ssg::util::Relay>("ssg.util.relay"); }
