#pragma once
// Helpers for the DDS tests that run `dfg` processes: a temporary folder, spawning and reaping
// `dfg` with its output in a log, reading files back.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace dfg::testproc {

/// A folder for one test's files, removed afterwards unless the test failed.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/dfg_dds_test_XXXXXX";
    const char* d = mkdtemp(tmpl);
    path = d ? d : "/tmp";
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure() && path.rfind("/tmp/dfg_dds_test_", 0) == 0)
      std::system(("rm -rf '" + path + "'").c_str());
  }
};

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream f(path);
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// A child process, in a process group of its own, its output in `log`.
struct Proc {
  pid_t pid = -1;
  std::string log;
};

inline Proc spawn(const std::string& exe, const std::vector<std::string>& args,
                  const std::string& log) {
  Proc p;
  p.log = log;
  p.pid = fork();
  if (p.pid == 0) {
    setpgid(0, 0);
    // Dies with the test: a test killed by ctest's timeout must not leave a dfg process behind
    // on its DDS domain (one left by a timed-out run answered another run's calls).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    std::vector<std::string> a{exe};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return p;
}

/// The exit status, or -1 after `timeout` (the process is then killed).
inline int wait_exit(Proc& p, double timeout) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    int st = 0;
    pid_t r = waitpid(p.pid, &st, WNOHANG);
    if (r == p.pid) {
      p.pid = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    if (std::chrono::steady_clock::now() > end) {
      kill(p.pid, SIGKILL);
      waitpid(p.pid, &st, 0);
      p.pid = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Runs a shell command; its exit status and output (stdout and stderr).
inline int shell(const std::string& cmd, std::string* output = nullptr) {
  std::string o;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) o.append(buf, n);
  int st = pclose(p);
  if (output) *output = o;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace dfg::testproc
