#include "paths.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace dfg::drone_source {

namespace {

// The plugin's own file, from the address of a function in it (dladdr: glibc; the plugin is
// loaded with dlopen, so its path is the one the loader opened).
fs::path plugin_file() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&plugin_file), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  return ec ? fs::path(info.dli_fname) : p;
}

std::string find_share_dir() {
  fs::path dir = plugin_file().parent_path();
  std::error_code ec;
  for (int up = 0; up <= 4 && !dir.empty(); ++up) {
    fs::path cand = dir / "share" / "dfg";
    if (fs::is_directory(cand / "scenes", ec)) return cand.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return {};
}

}  // namespace

std::string share_dir() {
  // Looked up once: the plugin file does not move while it is loaded.
  static const std::string dir = find_share_dir();
  return dir;
}

std::string data_root() {
  if (const char* d = std::getenv("DFG_DATA"); d && *d) return d;
  const std::string share = share_dir();
  std::error_code ec;
  if (!share.empty() && fs::is_directory(fs::path(share) / "data", ec))
    return (fs::path(share) / "data").string();
  return {};
}

std::optional<std::string> resolve_path(const std::string& path,
                                        const std::vector<std::string>& bases,
                                        std::vector<std::string>& tried) {
  tried.clear();
  if (path.empty()) return std::nullopt;
  fs::path p(path);
  std::error_code ec;
  if (p.is_absolute()) {
    tried.push_back(path);
    if (fs::exists(p, ec)) return path;
    return std::nullopt;
  }
  for (const auto& b : bases) {
    if (b.empty()) continue;
    fs::path cand = fs::path(b) / p;
    tried.push_back(cand.lexically_normal().string());
    if (fs::exists(cand, ec)) return cand.lexically_normal().string();
  }
  return std::nullopt;
}

}  // namespace dfg::drone_source
