#pragma once
// The sim library tests' temporary folder (removed when the test binary exits) and the
// repository they were built from.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace dfg::sim::test {

inline std::string repo_dir() { return DFG_SOURCE_DIR; }

inline const std::filesystem::path& temp_dir() {
  struct Dir {
    std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("dfg_sim_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(p); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  };
  static Dir d;
  return d.p;
}

inline std::string write_temp(const std::string& name, const std::string& text) {
  auto p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace dfg::sim::test
