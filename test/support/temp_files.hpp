#pragma once
// Test helpers shared by node and library tests (test/support is on their include path): the
// repository and data folders they were built for, and a temporary folder per test binary that
// is removed when the binary exits.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace dfg::test_support {

/// The repository this test was built from.
inline std::string repo_dir() { return DFG_SOURCE_DIR; }

/// Real data: $DFG_DATA, else <repo>/../shared/data (tests that need it skip when absent).
inline std::string data_dir() {
  if (const char* d = std::getenv("DFG_DATA"); d && *d) return d;
  return std::string(DFG_SOURCE_DIR) + "/../shared/data";
}

/// The test binary's temporary folder, removed when the binary exits.
inline const std::filesystem::path& temp_dir() {
  struct Dir {
    std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("dfg_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(p); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  };
  static Dir d;
  return d.p;
}

/// Writes `text` to a file in the temporary folder; returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  auto p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace dfg::test_support
