// A stale plugin: its entry point stamps a plugin ABI the framework does not have.
// Written by hand instead of SSG_REGISTER_PLUGINS, as an old release's macro would be.
#include "ssg/framework/registry.h"

extern "C" __attribute__((visibility("default"))) void ssg_plugin_entry(ssg_plugin_entry_args* args) {
  args->plugin_abi = SSG_PLUGIN_ABI_VERSION + 41;
  args->plugin_framework_version = "0.0.1-stale";
}
