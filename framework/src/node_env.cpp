#include "dfg/node_env.hpp"

#include <spdlog/logger.h>

#include <filesystem>
#include <system_error>

#include "node_logger.hpp"

namespace dfg {

NodeEnv::NodeEnv() : NodeEnv("", "", nullptr) {}

NodeEnv::NodeEnv(std::string graph_dir, std::string host, std::shared_ptr<spdlog::logger> logger)
    : graph_dir_(std::move(graph_dir)), host_(std::move(host)), logger_(std::move(logger)) {
  if (!logger_) logger_ = detail::make_logger("node", detail::make_stderr_sink());
}

NodeEnv::~NodeEnv() = default;
NodeEnv::NodeEnv(const NodeEnv&) = default;
NodeEnv& NodeEnv::operator=(const NodeEnv&) = default;

const std::string& NodeEnv::graph_dir() const { return graph_dir_; }
const std::string& NodeEnv::host() const { return host_; }
spdlog::logger& NodeEnv::log() const { return *logger_; }

std::string NodeEnv::resolve_path(const std::string& path) const {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || graph_dir_.empty()) return path;
  const fs::path in_graph_dir = fs::path(graph_dir_) / path;
  std::error_code ec;  // an unreadable folder is "not there", never an exception
  if (fs::exists(in_graph_dir, ec)) return in_graph_dir.lexically_normal().string();
  return path;
}

}  // namespace dfg
