#pragma once
// Loggers for node instances: one spdlog logger per node, named by its id, over a sink that
// the owner (executor or harness) creates and shares among its nodes.
#include <memory>
#include <string>

#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace dfg::detail {

inline std::shared_ptr<spdlog::sinks::sink> make_stderr_sink() {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  return sink;
}

inline std::shared_ptr<spdlog::logger> make_logger(
    const std::string& name, const std::shared_ptr<spdlog::sinks::sink>& sink) {
  auto logger = std::make_shared<spdlog::logger>(name, sink);
  logger->set_level(spdlog::level::info);
  return logger;
}

}  // namespace dfg::detail
