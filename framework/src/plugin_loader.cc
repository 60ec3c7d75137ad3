#include "ssg/framework/plugin_loader.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

namespace ssg {
namespace fs = std::filesystem;
namespace {

using EntryFn = void (*)(ssg_plugin_entry_args*);

std::string ExecutableDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

bool HasElfMagic(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char magic[4] = {};
  ssize_t n = ::read(fd, magic, 4);
  ::close(fd);
  return n == 4 && std::memcmp(magic, "\x7f" "ELF", 4) == 0;
}

}  // namespace

PluginLoader::PluginLoader() : PluginLoader(DefaultSearchPath()) {}

PluginLoader::PluginLoader(std::vector<std::string> search_path)
    : search_path_(std::move(search_path)) {}

std::vector<std::string> PluginLoader::DefaultSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SSG_PLUGIN_PATH")) {
    std::string s(env);
    size_t start = 0;
    while (start <= s.size()) {
      size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  std::string exe_dir = ExecutableDir();
  if (!exe_dir.empty()) {
    // The build tree uses lib/; an install may use a multiarch libdir (lib/x86_64-linux-gnu).
    for (const char* rel : {"lib/ssg/plugins", SSG_PLUGIN_INSTALL_RELDIR}) {
      std::string d = (fs::path(exe_dir) / ".." / rel).lexically_normal().string();
      if (std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
    }
  }
  return dirs;
}

void PluginLoader::Load(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw PluginError(fmt::format("plugin library '{}' not found", path));
  }
  std::string canonical = fs::canonical(path, ec).string();
  if (ec) canonical = path;
  if (std::find(loaded_.begin(), loaded_.end(), canonical) != loaded_.end()) return;
  if (!HasElfMagic(path)) {
    throw PluginError(fmt::format("'{}' is not a plugin: not a shared library (no ELF header)", path));
  }
  // RTLD_LOCAL keeps one plugin's symbols from resolving another's; the framework's
  // own symbols come from the already loaded libssg_framework.so.
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw PluginError(fmt::format("cannot load plugin library '{}': {}", path, dlerror()));
  }
  auto entry = reinterpret_cast<EntryFn>(dlsym(handle, SSG_PLUGIN_ENTRY_SYMBOL));
  if (entry == nullptr) {
    dlclose(handle);
    throw PluginError(fmt::format(
        "'{}' is not a scoopgrasp plugin: it has no '{}' entry symbol (use SSG_REGISTER_PLUGINS "
        "and build it with ssg_add_plugin)",
        path, SSG_PLUGIN_ENTRY_SYMBOL));
  }
  // First call without the registry: the plugin only writes its ABI stamp.
  ssg_plugin_entry_args args{};
  args.struct_size = sizeof(args);
  args.host_abi = SSG_PLUGIN_ABI_VERSION;
  args.registry = nullptr;
  entry(&args);
  if (args.plugin_abi != SSG_PLUGIN_ABI_VERSION) {
    std::string pv = args.plugin_framework_version ? args.plugin_framework_version : "unknown";
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin library '{}' was built for plugin ABI {} (framework {}), this framework has ABI "
        "{} (framework {}): rebuild the plugin against this framework",
        path, args.plugin_abi, pv, SSG_PLUGIN_ABI_VERSION, SSG_VERSION_STRING));
  }
  // Register into a scratch registry first, so that a duplicate id leaves the real one
  // untouched and names both libraries.
  Registry scratch;
  scratch.set_current_library(canonical, args.plugin_framework_version ? args.plugin_framework_version : "");
  args.registry = &scratch;
  try {
    entry(&args);
  } catch (const std::exception& e) {
    throw PluginError(fmt::format("plugin library '{}' failed while registering: {}", path, e.what()));
  }
  for (const PluginDescriptor* d : scratch.All()) {
    if (const PluginDescriptor* old = registry_.TryFind(d->id)) {
      if (old->library != d->library) {
        throw PluginError(fmt::format(
            "plugin id '{}' is registered twice: by {} and by {}; ids must be unique, remove one "
            "library from the search path or rename the id",
            d->id, old->library.empty() ? "the executable" : old->library, d->library));
      }
    }
  }
  for (const PluginDescriptor* d : scratch.All()) registry_.AddDescriptor(*d);
  loaded_.push_back(canonical);
  // The handle is deliberately never closed: factories and vtables live in it.
}

void PluginLoader::LoadAll() {
  for (const auto& dir : search_path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("lib", 0) == 0 && e.path().extension() == ".so") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        Load(f);
      } catch (const PluginError& err) {
        problems_.push_back(Problem{f, err.what()});
      }
    }
  }
}

const PluginDescriptor& PluginLoader::Find(const std::string& id, const PluginKind* kind) const {
  try {
    return registry_.Find(id, kind);
  } catch (const PluginError& e) {
    std::string msg = e.what();
    msg += fmt::format(". Searched: {}", search_path_.empty() ? "(nothing)" : "");
    for (size_t i = 0; i < search_path_.size(); ++i) msg += (i ? ":" : "") + search_path_[i];
    for (const auto& p : problems_) msg += fmt::format("\n  could not load {}: {}", p.library, p.message);
    throw PluginError(msg);
  }
}

}  // namespace ssg
