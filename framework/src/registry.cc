#include "ssg/framework/registry.h"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ssg {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void Registry::AddDescriptor(PluginDescriptor d) {
  if (d.id.empty()) throw PluginError("a plugin was registered with an empty id");
  if (d.library.empty()) d.library = current_library_;
  if (d.version.empty()) d.version = current_version_;
  auto it = plugins_.find(d.id);
  if (it != plugins_.end()) {
    const PluginDescriptor& old = it->second;
    if (old.type_name == d.type_name && old.library == d.library) return;
    throw PluginError(fmt::format(
        "plugin id '{}' is registered twice: by {} and by {}; ids must be unique, rename one",
        d.id, old.library.empty() ? "the executable" : old.library,
        d.library.empty() ? "the executable" : d.library));
  }
  plugins_.emplace(d.id, std::move(d));
}

const PluginDescriptor* Registry::TryFind(const std::string& id) const {
  auto it = plugins_.find(id);
  return it == plugins_.end() ? nullptr : &it->second;
}

const PluginDescriptor& Registry::Find(const std::string& id, const PluginKind* kind) const {
  if (const PluginDescriptor* d = TryFind(id)) {
    if (kind != nullptr && d->kind != *kind) {
      throw PluginError(fmt::format("plugin '{}' is a {}, a {} is needed here", id,
                                    PluginKindName(d->kind), PluginKindName(*kind)));
    }
    return *d;
  }
  std::vector<std::string> known;
  std::string nearest;
  size_t best = SIZE_MAX;
  for (const auto& [k, d] : plugins_) {
    if (kind != nullptr && d.kind != *kind) continue;
    known.push_back(k);
    size_t dist = EditDistance(id, k);
    if (dist < best) {
      best = dist;
      nearest = k;
    }
  }
  std::string msg = fmt::format("unknown plugin id '{}'", id);
  if (!nearest.empty() && best <= std::max<size_t>(3, id.size() / 3)) {
    msg += fmt::format("; did you mean '{}'?", nearest);
  }
  msg += fmt::format(" Known {}ids: {}", kind ? std::string(PluginKindName(*kind)) + " " : "",
                     known.empty() ? std::string("(none)") : fmt::format("{}", fmt::join(known, ", ")));
  throw PluginError(msg);
}

std::vector<const PluginDescriptor*> Registry::All() const {
  std::vector<const PluginDescriptor*> out;
  for (const auto& [k, d] : plugins_) out.push_back(&d);
  return out;
}

}  // namespace ssg
