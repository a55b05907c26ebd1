#include "process_stats.hpp"

#include <dirent.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dfg::resource_monitor {

namespace {

/// The number after "Key:" at the start of a line of a status text ("VmRSS:\t  1234 kB").
std::optional<std::int64_t> field(const std::string& text, const std::string& key) {
  const std::string lines = "\n" + text;
  const std::size_t pos = lines.find("\n" + key + ":");
  if (pos == std::string::npos) return std::nullopt;
  const char* begin = lines.c_str() + pos + key.size() + 2;
  while (*begin == ' ' || *begin == '\t') ++begin;
  if (*begin < '0' || *begin > '9') return std::nullopt;  // nothing on this line
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (end == begin || errno != 0 || v < 0) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

}  // namespace

std::optional<ProcessStats> parse_status(const std::string& text) {
  auto rss = field(text, "VmRSS"), peak = field(text, "VmHWM"), vm = field(text, "VmSize"),
       threads = field(text, "Threads");
  if (!rss || !peak || !vm || !threads) return std::nullopt;
  ProcessStats s;
  s.rss_kb = *rss;
  s.rss_peak_kb = *peak;
  s.vm_kb = *vm;
  s.threads = *threads;
  return s;
}

std::optional<ProcessStats> read_process_stats(std::string* error) {
  std::ifstream in("/proc/self/status");
  std::stringstream text;
  text << in.rdbuf();
  auto s = in ? parse_status(text.str()) : std::nullopt;
  if (!s) {
    if (error) *error = "/proc/self/status cannot be read or lacks VmRSS/VmHWM/VmSize/Threads";
    return std::nullopt;
  }
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) {
    if (error) *error = std::string("/proc/self/fd: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::int64_t n = 0;
  while (const dirent* e = readdir(dir))
    if (e->d_name[0] != '.') ++n;
  closedir(dir);
  s->fds = n > 0 ? n - 1 : 0;  // the listing's own descriptor is one of them
  return s;
}

}  // namespace dfg::resource_monitor
