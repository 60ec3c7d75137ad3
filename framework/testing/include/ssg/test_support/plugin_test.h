#pragma once

// What every test of a plugin needs: a DDS domain of its own, topic names of its own,
// and the plugin loaded from its real .so, as a deployment would load it. Target
// ssg::test_support (header only, GoogleTest).

#include <gtest/gtest.h>
#include <unistd.h>

#include <map>
#include <memory>
#include <string>

#include "ssg/framework/plugin_loader.h"

namespace ssg::test_support {

/// A DDS domain private to this test process (1 + pid % 200), so that tests running in
/// parallel never see each other's samples.
inline uint32_t TestDomain() { return 1 + static_cast<uint32_t>(getpid()) % 200; }

/// "test/<pid>/<test name>/<base>": a topic no other test uses.
inline std::string UniqueTopic(const std::string& base) {
  return "test/" + std::to_string(getpid()) + "/" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/" + base;
}

/// A loader that has loaded exactly `library` (once per process and path).
inline PluginLoader& LoaderFor(const std::string& library) {
  static auto* loaders = new std::map<std::string, std::unique_ptr<PluginLoader>>;
  auto& l = (*loaders)[library];
  if (!l) {
    l = std::make_unique<PluginLoader>(std::vector<std::string>{});
    l->Load(library);
  }
  return *l;
}

/// A new instance of plugin `id` from `library`.
inline std::unique_ptr<Component> MakePlugin(const std::string& library, const std::string& id) {
  return LoaderFor(library).Find(id).factory();
}

}  // namespace ssg::test_support
