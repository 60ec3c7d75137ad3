#pragma once

#include <memory>
#include <string>

#include "ssg/framework/component.h"
#include "ssg/hand/config_selector.h"
#include "ssg/msgs/types.h"

namespace ssg::selector {

/// What the two selector plugins share: the ports and the glue from a detection to a
/// ssg::hand::ConfigSelector and back. Input `objects` (DetectedObjects); output
/// `config` (GraspConfiguration), one per valid object, in the detection's frame.
/// Objects with bad sizes or poses, and empty detections, are logged and skipped.
class SelectorComponent : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kConfigSelector;

  void OnConfigure() override;

 protected:
  SelectorComponent();
  /// Builds the selector from the parameters (called in OnConfigure).
  virtual std::unique_ptr<hand::ConfigSelector> MakeSelector() const = 0;

 private:
  void OnObjects(const ssg_msgs_DetectedObjects& msg);

  Output<ssg_msgs_GraspConfiguration>* out_;
  std::unique_ptr<hand::ConfigSelector> selector_;
};

}  // namespace ssg::selector
