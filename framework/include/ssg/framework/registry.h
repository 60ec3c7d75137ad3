#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/framework/version.h"

namespace ssg {

/// One registered plugin: a factory under a dotted, globally unique id.
struct PluginDescriptor {
  std::string id;           ///< e.g. "ssg.segmenter.tabletop"
  PluginKind kind;
  std::string description;
  std::string library;      ///< file it was loaded from ("" if linked in)
  std::string version;      ///< framework version the library was built against
  std::string type_name;    ///< C++ type (mangled), to tell identical re-registrations
  std::function<std::unique_ptr<Component>()> factory;
};

/// Where plugins register themselves. A type registers with
///   registry.Add<MyComponent>("lab.sensor.my_camera");
/// and must derive from Component, be concrete, default-constructible, and declare
///   static constexpr ssg::PluginKind kKind = ...;
///   static constexpr const char* kDescription = "...";
class Registry {
 public:
  template <typename T>
  void Add(const std::string& id) {
    static_assert(std::is_base_of_v<Component, T>, "a plugin must derive from ssg::Component");
    static_assert(!std::is_abstract_v<T>, "a plugin must be a concrete class");
    static_assert(std::is_default_constructible_v<T>,
                  "a plugin needs a default constructor (declare ports and parameters in it)");
    PluginDescriptor d;
    d.id = id;
    d.kind = T::kKind;
    d.description = T::kDescription;
    d.type_name = typeid(T).name();
    d.factory = [] { return std::unique_ptr<Component>(new T()); };
    AddDescriptor(std::move(d));
  }

  /// Adds a descriptor. The identical entry (same id, same type, same library) again is
  /// a no-op; a different entry under a taken id throws PluginError naming both.
  void AddDescriptor(PluginDescriptor d);

  /// The plugin with `id`, or throws PluginError listing the known ids of the wanted
  /// kind (all kinds if `kind` is null) and the nearest match.
  const PluginDescriptor& Find(const std::string& id, const PluginKind* kind = nullptr) const;
  const PluginDescriptor* TryFind(const std::string& id) const;
  std::vector<const PluginDescriptor*> All() const;

  /// Set by the loader while a library's entry point runs.
  void set_current_library(std::string lib, std::string version) {
    current_library_ = std::move(lib);
    current_version_ = std::move(version);
  }

 private:
  std::map<std::string, PluginDescriptor> plugins_;
  std::string current_library_;
  std::string current_version_ = SSG_VERSION_STRING;
};

/// Levenshtein distance, for "did you mean" suggestions.
size_t EditDistance(const std::string& a, const std::string& b);

}  // namespace ssg

/// C layout handed to a plugin library's entry point. Never change existing fields.
struct ssg_plugin_entry_args {
  uint32_t struct_size;
  uint32_t host_abi;                   ///< SSG_PLUGIN_ABI_VERSION of the loader
  uint32_t plugin_abi;                 ///< written by the plugin
  const char* plugin_framework_version;///< written by the plugin
  void* registry;                      ///< ssg::Registry*, only if the ABI matches
};

#define SSG_PLUGIN_ENTRY_SYMBOL "ssg_plugin_entry"

/// The one entry point of a plugin library:
///   SSG_REGISTER_PLUGINS(registry) { registry.Add<Foo>("ssg.util.foo"); }
/// The plugin writes its ABI stamp first; the loader only hands over the registry
/// when the stamps match, so a stale library fails with a message, not a crash.
#define SSG_REGISTER_PLUGINS(registry_var)                                               \
  static void SsgRegisterPluginsImpl(::ssg::Registry& registry_var);                    \
  extern "C" __attribute__((visibility("default"))) void ssg_plugin_entry(              \
      ssg_plugin_entry_args* args) {                                                     \
    args->plugin_abi = SSG_PLUGIN_ABI_VERSION;                                          \
    args->plugin_framework_version = SSG_VERSION_STRING;                                \
    if (args->host_abi != SSG_PLUGIN_ABI_VERSION || args->registry == nullptr) return;  \
    SsgRegisterPluginsImpl(*static_cast<::ssg::Registry*>(args->registry));             \
  }                                                                                      \
  static void SsgRegisterPluginsImpl(::ssg::Registry& registry_var)
