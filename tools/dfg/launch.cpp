// `dfg launch GRAPH`: one `dfg run GRAPH --host H` process per host on this machine.
//
// Each child runs in a process group of its own (a Ctrl-C in the terminal reaches only the
// launcher, which forwards one SIGINT to every child, so they drain and stop cleanly; a second
// Ctrl-C kills them). Their stdout and stderr lines come out prefixed with "[host] ". When a child
// fails (non-zero exit or killed) and the host was named with --restart, it is started again (up
// to --max-restarts times, --restart-delay seconds after the failure: a host that fails at start
// does not respawn in a tight loop, and a test can hold a host down long enough to see what the
// others do without it). A host that fails for good leaves the others running: a drone must not
// stop flying because its ground station crashed, and its fail-safes are made for exactly that.
// --stop-on-failure stops every host instead (a test rig that wants one verdict for the whole).
// Either way the launcher's exit status is the first failure's.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

namespace dfg::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  std::string host;
  pid_t pid = -1;
  int out = -1, err = -1;  // read ends
  std::string out_buf, err_buf;
  bool running = false;
  int restarts = 0;
  int view_port = -1;            // its live view's port (--view), -1: none
  int status = 0;                // exit status (128 + signal when killed)
  bool done = false;             // exited and will not be restarted
  bool restart_pending = false;  // failed; started again at restart_at
  Clock::time_point restart_at{};
};

std::string self_exe(const std::string& fallback) {
  char buf[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return fallback;
  buf[n] = 0;
  return buf;
}

void emit(FILE* f, const std::string& host, const std::string& line) {
  std::fprintf(f, "[%s] %s\n", host.c_str(), line.c_str());
  std::fflush(f);
}

/// Reads what is available; prints complete lines. Returns false at end of file.
bool pump(int& fd, std::string& buf, FILE* f, const std::string& host) {
  char tmp[4096];
  ssize_t n = read(fd, tmp, sizeof tmp);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
  if (n <= 0) {
    if (!buf.empty()) emit(f, host, buf);
    buf.clear();
    close(fd);
    fd = -1;
    return false;
  }
  buf.append(tmp, static_cast<std::size_t>(n));
  std::size_t pos;
  while ((pos = buf.find('\n')) != std::string::npos) {
    emit(f, host, buf.substr(0, pos));
    buf.erase(0, pos + 1);
  }
  return true;
}

bool spawn(Child& c, const std::string& exe, const LaunchArgs& a, const sigset_t& blocked) {
  int po[2], pe[2];
  if (pipe(po) != 0 || pipe(pe) != 0) {
    std::perror("dfg launch: pipe");
    return false;
  }
  std::vector<std::string> args{exe, "run", a.graph, "--host", c.host};
  for (const auto& s : a.set) {
    args.push_back("--set");
    args.push_back(s);
  }
  if (a.duration > 0) {
    args.push_back("--duration");
    args.push_back(std::to_string(a.duration));
  }
  if (a.quiet) args.push_back("--quiet");
  if (!a.clock.empty()) {
    args.push_back("--clock");
    args.push_back(a.clock);
  }
  if (!a.record.empty()) {
    // A restarted host records into a new file: the one it was writing ends where it failed.
    args.push_back("--record");
    args.push_back(a.record + "-" + c.host + (c.restarts ? "." + std::to_string(c.restarts) : "") +
                   ".mcap");
  }
  if (c.view_port >= 0) {
    args.push_back("--view");
    args.push_back(std::to_string(c.view_port));
  }
  if (!a.metrics.empty()) {  // like --record: a restarted host writes a file of its own
    args.push_back("--metrics");
    args.push_back(a.metrics + "-" + c.host + (c.restarts ? "." + std::to_string(c.restarts) : "") +
                   ".json");
  }
  pid_t pid = fork();
  if (pid < 0) {
    std::perror("dfg launch: fork");
    return false;
  }
  if (pid == 0) {
    setpgid(0, 0);
    dup2(po[1], STDOUT_FILENO);
    dup2(pe[1], STDERR_FILENO);
    close(po[0]);
    close(po[1]);
    close(pe[0]);
    close(pe[1]);
    // SIGINT and SIGTERM stay blocked through exec (with their default action, whatever the
    // launcher inherited): one sent before `dfg run` is ready stays pending until its signal
    // thread takes it, instead of being lost or killing the process half started.
    (void)blocked;
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigset_t chld;
    sigemptyset(&chld);
    sigaddset(&chld, SIGCHLD);
    sigprocmask(SIG_UNBLOCK, &chld, nullptr);
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also from here: no race with a signal sent right away
  close(po[1]);
  close(pe[1]);
  fcntl(po[0], F_SETFL, O_NONBLOCK);
  fcntl(pe[0], F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.out = po[0];
  c.err = pe[0];
  c.running = true;
  std::fprintf(stderr, "[launch] host %s: pid %d started\n", c.host.c_str(), static_cast<int>(pid));
  return true;
}

void signal_all(std::vector<Child>& children, int sig) {
  for (auto& c : children)
    if (c.running && c.pid > 0) kill(-c.pid, sig);
}

}  // namespace

int cmd_launch(const LaunchArgs& a, const std::string& argv0) {
  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  try {
    LoadOptions o;
    o.overrides = a.set;
    g = load_graph(a.graph, catalog, o);
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    return 1;
  }
  if (g.hosts.empty()) {
    std::fprintf(stderr, "%s declares no hosts: use `dfg run` for a graph of one process\n",
                 a.graph.c_str());
    return 1;
  }
  std::vector<Child> children;
  int host_index = 0;  // the view's port follows the hosts' order (by name), launched or not
  for (const auto& [h, _] : g.hosts) {
    if (a.hosts.empty() || std::find(a.hosts.begin(), a.hosts.end(), h) != a.hosts.end()) {
      children.push_back({h});
      if (a.view_port >= 0) {
        children.back().view_port = a.view_port + host_index;
        std::fprintf(stderr, "dfg launch: host %s: live view on ws://127.0.0.1:%d\n", h.c_str(),
                     children.back().view_port);
      }
    }
    ++host_index;
  }
  for (const auto& h : a.hosts)
    if (!g.hosts.count(h)) {
      std::fprintf(stderr, "%s declares no host '%s'\n", a.graph.c_str(), h.c_str());
      return 1;
    }
  for (const auto& h : a.restart)
    if (!g.hosts.count(h)) {
      std::fprintf(stderr, "--restart %s: %s declares no such host\n", h.c_str(), a.graph.c_str());
      return 1;
    }

  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  sigaddset(&sigs, SIGCHLD);
  sigprocmask(SIG_BLOCK, &sigs, nullptr);
  int sfd = signalfd(-1, &sigs, SFD_NONBLOCK | SFD_CLOEXEC);

  std::string exe = self_exe(argv0);
  for (auto& c : children)
    if (!spawn(c, exe, a, sigs)) return 1;

  int interrupts = 0;
  int first_failure = 0;
  bool stopping = false;
  bool kill_pending = false;
  Clock::time_point kill_at{};
  auto stop_all = [&](const char* why) {
    if (stopping) return;
    stopping = true;
    std::fprintf(stderr, "[launch] %s: stopping every host\n", why);
    signal_all(children, SIGINT);
    kill_pending = true;
    kill_at = Clock::now() + std::chrono::seconds(15);
  };
  auto on_failure = [&](const std::string& host, const char* what) {
    if (a.stop_on_failure) {
      stop_all(("host " + host + " " + what).c_str());
    } else if (!stopping) {
      std::fprintf(stderr,
                   "[launch] host %s %s: the other hosts run on (--stop-on-failure stops them)\n",
                   host.c_str(), what);
    }
  };

  for (;;) {
    bool any_open = false, any_running = false;
    std::vector<pollfd> fds{{sfd, POLLIN, 0}};
    for (auto& c : children) {
      if (c.out >= 0) fds.push_back({c.out, POLLIN, 0});
      if (c.err >= 0) fds.push_back({c.err, POLLIN, 0});
      any_open = any_open || c.out >= 0 || c.err >= 0;
      any_running = any_running || c.running || c.restart_pending;
    }
    if (!any_open && !any_running) break;
    poll(fds.data(), fds.size(), 200);
    for (auto& c : children) {
      if (c.out >= 0) pump(c.out, c.out_buf, stdout, c.host);
      if (c.err >= 0) pump(c.err, c.err_buf, stderr, c.host);
    }
    signalfd_siginfo si;
    while (read(sfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
      if (si.ssi_signo == SIGINT || si.ssi_signo == SIGTERM) {
        if (++interrupts == 1) {
          stop_all(si.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM");
        } else {
          std::fprintf(stderr, "[launch] killing every host\n");
          signal_all(children, SIGKILL);
        }
      }
    }
    // Reap.
    for (auto& c : children) {
      if (!c.running) continue;
      int st = 0;
      pid_t r = waitpid(c.pid, &st, WNOHANG);
      if (r != c.pid) continue;
      // Print what is left in the pipes before the verdict.
      while (c.out >= 0 && pump(c.out, c.out_buf, stdout, c.host)) {
      }
      while (c.err >= 0 && pump(c.err, c.err_buf, stderr, c.host)) {
      }
      c.running = false;
      c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      if (WIFSIGNALED(st))
        std::fprintf(stderr, "[launch] host %s: killed by signal %d\n", c.host.c_str(),
                     WTERMSIG(st));
      else
        std::fprintf(stderr, "[launch] host %s: exited with status %d\n", c.host.c_str(), c.status);
      bool failed = c.status != 0 && !(stopping && c.status == 130);
      bool may_restart = std::find(a.restart.begin(), a.restart.end(), c.host) != a.restart.end();
      if (failed && may_restart && !stopping && c.restarts < a.max_restarts) {
        ++c.restarts;
        std::fprintf(stderr, "[launch] restarting host %s (%d of %d) in %g s\n", c.host.c_str(),
                     c.restarts, a.max_restarts, a.restart_delay);
        c.restart_pending = true;
        c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(a.restart_delay));
        continue;
      }
      c.done = true;
      if (failed) {
        if (!first_failure) first_failure = c.status;
        on_failure(c.host, "failed");
      }
    }
    for (auto& c : children) {
      if (!c.restart_pending) continue;
      if (stopping) {  // stopped while waiting to restart: it stays down
        c.restart_pending = false;
        c.done = true;
      } else if (Clock::now() >= c.restart_at) {
        c.restart_pending = false;
        if (!spawn(c, exe, a, sigs)) {
          c.done = true;
          if (!first_failure) first_failure = c.status;
          on_failure(c.host, "could not be restarted");
        }
      }
    }
    if (kill_pending && Clock::now() > kill_at) {
      std::fprintf(stderr, "[launch] hosts still running after 15 s: killing them\n");
      signal_all(children, SIGKILL);
      kill_pending = false;
    }
  }
  close(sfd);
  if (first_failure) return first_failure;
  for (const auto& c : children)
    if (c.status != 0 && !(interrupts && c.status == 130)) return c.status;
  return 0;
}

}  // namespace dfg::cli
