#include "paths.hpp"

#include <cstdlib>
#include <filesystem>

#ifndef DFG_DRONE_SOURCE_REPO
#define DFG_DRONE_SOURCE_REPO "."
#endif

namespace fs = std::filesystem;

namespace dfg::drone_source {

std::string repo_root() { return DFG_DRONE_SOURCE_REPO; }

std::string data_root() {
  if (const char* d = std::getenv("DFG_DATA"); d && *d) return d;
  return repo_root() + "/../shared/data";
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
