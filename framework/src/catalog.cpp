#include <dirent.h>
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <string>

#include "dfg/node.hpp"
#include "dfg/plugin.hpp"

#ifndef DFG_BUILD_PLUGIN_DIR
#define DFG_BUILD_PLUGIN_DIR ""
#endif
#ifndef DFG_BUILD_DIR
#define DFG_BUILD_DIR ""
#endif

namespace dfg {

struct Catalog::Library {
  void* handle = nullptr;
  std::string path;
  ~Library() {
    // Plugins are never unloaded while the process lives: node objects, their vtables and
    // static data of the libraries they pull in (OpenCV, CGAL) may still be referenced by
    // destructors running at exit. The OS reclaims them at process end.
  }
};

Catalog::Catalog() = default;
Catalog::~Catalog() = default;
Catalog::Catalog(Catalog&&) noexcept = default;
Catalog& Catalog::operator=(Catalog&&) noexcept = default;

std::vector<std::string> Catalog::default_search_path() {
  std::vector<std::string> path;
  if (const char* env = std::getenv("DFG_PLUGIN_PATH")) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) path.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  // Where this libdfg.so lives decides the rest: in the build tree, the build tree's plugin
  // folder; installed, <libdir>/dfg/plugins next to it (so a relocated prefix keeps working).
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&Catalog::default_search_path), &info) && info.dli_fname) {
    char real[PATH_MAX];
    std::string lib =
        realpath(info.dli_fname, real) ? std::string(real) : std::string(info.dli_fname);
    std::string build_dir = DFG_BUILD_DIR;
    if (!build_dir.empty() && lib.rfind(build_dir + "/", 0) == 0)
      path.emplace_back(DFG_BUILD_PLUGIN_DIR);
    auto slash = lib.rfind('/');
    if (slash != std::string::npos) path.push_back(lib.substr(0, slash) + "/dfg/plugins");
  }
  std::vector<std::string> unique;
  for (auto& p : path) {
    char real[PATH_MAX];
    std::string key = realpath(p.c_str(), real) ? std::string(real) : p;
    if (std::find(unique.begin(), unique.end(), key) == unique.end()) unique.push_back(key);
  }
  return unique;
}

Catalog Catalog::from_search_path() {
  Catalog c;
  for (const auto& dir : default_search_path()) c.load_folder(dir);
  return c;
}

Catalog Catalog::on_demand(std::vector<std::string> folders) {
  Catalog c;
  c.searched_ = std::move(folders);
  c.deferred_ = c.searched_;
  return c;
}

void Catalog::load_folder(const std::string& dir) {
  searched_.push_back(dir);
  load_folder_now(dir);
}

void Catalog::load_deferred() const {
  if (deferred_.empty()) return;
  std::vector<std::string> dirs;
  dirs.swap(deferred_);
  for (const auto& dir : dirs) load_folder_now(dir);
}

std::vector<std::string> Catalog::loaded_plugins() const {
  std::vector<std::string> out;
  for (const auto& lib : libraries_) out.push_back(lib->path);
  return out;
}

void Catalog::load_folder_now(const std::string& dir) const {
  DIR* d = opendir(dir.c_str());
  if (!d) return;
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    std::string name = e->d_name;
    if (name.rfind("libdfg_", 0) == 0 && name.size() > 3 &&
        name.compare(name.size() - 3, 3, ".so") == 0)
      files.push_back(dir + "/" + name);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_plugin_now(f);
}

bool Catalog::load_plugin(const std::string& path) { return load_plugin_now(path); }

bool Catalog::load_plugin_now(const std::string& path) const {
  for (const auto& lib : libraries_)
    if (lib->path == path) return true;
  for (const auto& f : failures_)  // tried already (on demand: by name, then with its folder)
    if (f.path == path) return false;
  // RTLD_LOCAL: plugins do not see each other's symbols (no node includes another node).
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* err = dlerror();
    failures_.push_back(
        {path, std::string("cannot load: ") + (err ? err : "unknown dlopen error")});
    return false;
  }
  auto lib = std::make_unique<Library>();
  lib->handle = h;
  lib->path = path;
  auto* abi = static_cast<const std::uint32_t*>(dlsym(h, "dfg_plugin_abi"));
  if (!abi) {
    failures_.push_back(
        {path, "not a dfg plugin: it exports no 'dfg_plugin_abi' (use DFG_NODE or DFG_PLUGIN)"});
    libraries_.push_back(std::move(lib));
    return false;
  }
  if (*abi != kAbiVersion) {
    failures_.push_back({path, "built for dfg plugin ABI version " + std::to_string(*abi) +
                                   ", but this framework (dfg " + kVersion + ") has ABI version " +
                                   std::to_string(kAbiVersion) +
                                   "; rebuild the plugin against it"});
    libraries_.push_back(std::move(lib));
    return false;
  }
  using ManifestFn = const PluginManifest* (*)();
  auto fn = reinterpret_cast<ManifestFn>(dlsym(h, "dfg_plugin_manifest"));
  const PluginManifest* m = fn ? fn() : nullptr;
  if (!m || m->abi_version != kAbiVersion) {
    failures_.push_back({path, "plugin manifest missing or inconsistent with its ABI version"});
    libraries_.push_back(std::move(lib));
    return false;
  }
  for (std::size_t i = 0; i < m->count; ++i) add_now(m->types[i], path);
  libraries_.push_back(std::move(lib));
  return true;
}

void Catalog::add(const NodeTypeEntry& entry, const std::string& origin) { add_now(entry, origin); }

void Catalog::add_now(const NodeTypeEntry& entry, const std::string& origin) const {
  NodeType t;
  t.name = entry.name;
  t.plugin = origin;
  t.create = entry.create;
  t.make = entry.create;
  try {
    entry.declare(t.contract);
  } catch (const std::exception& e) {
    failures_.push_back({origin, "declare() of node type '" + t.name + "' threw: " + e.what()});
    return;
  }
  auto problems = t.contract.self_check();
  if (!problems.empty()) {
    // Every problem, as graph validation reports every error: one fix per rebuild is slow.
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    failures_.push_back({origin, "node type '" + t.name + "' has an inconsistent contract (" +
                                     std::to_string(problems.size()) + " problem" +
                                     (problems.size() == 1 ? "" : "s") + "): " + all});
    return;
  }
  auto existing = types_.find(t.name);
  if (existing != types_.end()) {
    failures_.push_back({origin, "node type '" + t.name + "' is already provided by " +
                                     existing->second.plugin + "; this one is ignored"});
    return;
  }
  types_.emplace(t.name, std::move(t));
}

bool Catalog::add_in_process(const std::string& name, Contract contract, NodeMaker make,
                             const std::string& origin) {
  auto problems = contract.self_check();
  if (!problems.empty() || !make) {
    std::string all = make ? "" : "no maker";
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    failures_.push_back({origin, "node type '" + name + "' cannot be registered: " + all});
    return false;
  }
  auto existing = types_.find(name);
  if (existing != types_.end() && existing->second.create) {
    failures_.push_back({origin, "node type '" + name + "' is already provided by " +
                                     existing->second.plugin + "; this one is ignored"});
    return false;
  }
  NodeType t;
  t.name = name;
  t.plugin = origin;
  t.contract = std::move(contract);
  t.make = std::move(make);
  types_[name] = std::move(t);
  return true;
}

const NodeType* Catalog::find_loaded(const std::string& type) const {
  auto it = types_.find(type);
  return it == types_.end() ? nullptr : &it->second;
}

const NodeType* Catalog::find(const std::string& type) const {
  auto it = types_.find(type);
  if (it != types_.end() || deferred_.empty()) return it == types_.end() ? nullptr : &it->second;
  // On demand: the plugin named after the type first (only a plain name makes a file name).
  const bool plain = !type.empty() && std::all_of(type.begin(), type.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  });
  if (plain) {
    for (const auto& dir : deferred_) {
      const std::string path = dir + "/libdfg_" + type + ".so";
      if (access(path.c_str(), F_OK) != 0) continue;
      load_plugin_now(path);
      it = types_.find(type);
      if (it != types_.end()) return &it->second;
    }
  }
  load_deferred();
  it = types_.find(type);
  return it == types_.end() ? nullptr : &it->second;
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> Catalog::nearest(const std::string& type, std::size_t n) const {
  load_deferred();
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& [name, t] : types_) {
    std::size_t d = edit_distance(type, name);
    // a prefix or substring match is as good as a near miss
    if (name.find(type) != std::string::npos || type.find(name) != std::string::npos)
      d = std::min<std::size_t>(d, 2);
    if (d <= std::max<std::size_t>(3, type.size() / 2)) scored.emplace_back(d, name);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < n; ++i) out.push_back(scored[i].second);
  return out;
}

}  // namespace dfg
