#pragma once

#include <dds/dds.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ssg {

/// Message types the tools (ssg echo, ssg topics) can read without knowing them at
/// compile time: IDL type name -> descriptor and a JSON printer.
struct MessageTypeInfo {
  const dds_topic_descriptor_t* descriptor = nullptr;
  /// One JSON object, no newline. `sample` points to the C struct of this type.
  /// Large arrays (point clouds) are summarised unless `full` is set.
  std::function<std::string(const void* sample, bool full)> to_json;
};

class TypeRegistry {
 public:
  /// The process-wide registry; the framework's own types are always in it.
  static TypeRegistry& Global();
  void Add(const MessageTypeInfo& info);
  /// By IDL name as DDS reports it ("ssg::msgs::Wrench"); null if unknown.
  const MessageTypeInfo* Find(const std::string& type_name) const;
  std::vector<std::string> Names() const;

 private:
  std::map<std::string, MessageTypeInfo> types_;
};

}  // namespace ssg
