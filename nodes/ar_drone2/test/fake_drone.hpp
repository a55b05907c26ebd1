#pragma once
// A scripted AR.Drone 2.0 on loopback for the tests: navdata packets laid out as in the SDK 2.0
// developer guide (ch. 7: navdata_t header, navdata_demo_t option, navdata_cks_t), the drone's
// AT command socket, and a TCP video server. Ports are ephemeral.
#include <arpa/inet.h>
#include <dirent.h>
#include <linux/sock_diag.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace dfg::ar_drone2::testing {

/// Little-endian packet writer.
struct Bytes {
  std::vector<std::uint8_t> b;
  void u16(std::uint16_t v) {
    b.push_back(std::uint8_t(v));
    b.push_back(std::uint8_t(v >> 8));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(std::uint8_t(v >> (8 * i)));
  }
  void f32(float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    u32(v);
  }
};

struct Demo {
  std::uint32_t ctrl_state = 0x00020000;  // CTRL_LANDED << 16
  std::uint32_t battery = 80;
  float theta = 0, phi = 0, psi = 0;  // milli-degrees
  std::int32_t altitude = 0;
  float vx = 0, vy = 0, vz = 0;  // mm/s
  std::uint32_t num_frames = 0;
};

/// A navdata datagram: header (magic, state, sequence, vision flag), the demo option (tag 0,
/// 148 bytes) unless `demo` is null, then the checksum option (tag 0xFFFF, size 8).
inline std::vector<std::uint8_t> navdata_packet(std::uint32_t state, std::uint32_t sequence,
                                                const Demo* demo) {
  Bytes p;
  p.u32(0x55667788);
  p.u32(state);
  p.u32(sequence);
  p.u32(0);  // vision_defined
  if (demo) {
    const std::size_t start = p.b.size();
    p.u16(0);    // NAVDATA_DEMO_TAG
    p.u16(148);  // sizeof(navdata_demo_t)
    p.u32(demo->ctrl_state);
    p.u32(demo->battery);
    p.f32(demo->theta);
    p.f32(demo->phi);
    p.f32(demo->psi);
    p.u32(static_cast<std::uint32_t>(demo->altitude));
    p.f32(demo->vx);
    p.f32(demo->vy);
    p.f32(demo->vz);
    p.u32(demo->num_frames);
    // detection_camera_rot (3x3), _trans (3), tag_index, camera_type, drone_camera_rot, _trans
    for (int i = 0; i < 9; ++i) p.f32(i % 4 == 0 ? 1.f : 0.f);
    for (int i = 0; i < 3; ++i) p.f32(0);
    p.u32(0);
    p.u32(0);
    for (int i = 0; i < 9; ++i) p.f32(i % 4 == 0 ? 1.f : 0.f);
    for (int i = 0; i < 3; ++i) p.f32(0);
    if (p.b.size() - start != 148) throw std::logic_error("demo option layout");
  }
  std::uint32_t cks = 0;
  for (auto c : p.b) cks += c;
  p.u16(0xFFFF);  // NAVDATA_CKS_TAG
  p.u16(8);
  p.u32(cks);
  return p.b;
}

inline sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

inline int bound_udp(int& port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a = loopback(0);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  port = ntohs(a.sin_port);
  return fd;
}

inline void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

/// The drone's two UDP sockets.
class FakeDrone {
 public:
  FakeDrone() {
    nav_fd_ = bound_udp(nav_port_);
    at_fd_ = bound_udp(at_port_);
  }
  ~FakeDrone() {
    close(nav_fd_);
    close(at_fd_);
  }
  int navdata_port() const { return nav_port_; }
  int at_port() const { return at_port_; }

  /// Wake-up datagrams received on the navdata port (remembers the sender for navdata).
  int wakeups(int wait_ms = 50) {
    int k = 0;
    pollfd p{nav_fd_, POLLIN, 0};
    while (poll(&p, 1, wait_ms) > 0) {
      std::uint8_t buf[64];
      socklen_t n = sizeof client_;
      if (recvfrom(nav_fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&client_), &n) > 0) ++k;
      wait_ms = 5;
    }
    return k;
  }
  /// Sends a navdata packet to the node and returns once it lies in the node's socket, so that
  /// the next step of the manual clock reads it. A fixed sleep was not enough: on a loaded
  /// machine loopback delivery can take longer (a packet not read after a 2 ms sleep failed a
  /// test under a parallel ctest; Linux may defer it to its softirq thread). The node runs in
  /// this process, so its socket is found by the address its wake-ups came from, and its
  /// receive queue's memory (SO_MEMINFO) grows when the packet arrives; at most 2 s, then the
  /// test goes on as before.
  void send_navdata(const std::vector<std::uint8_t>& d) {
    const int node = node_socket();
    const std::uint32_t queued = receive_queue_bytes(node);
    sendto(nav_fd_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&client_), sizeof client_);
    if (node < 0) {
      settle();
      return;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (receive_queue_bytes(node) <= queued && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  /// Every AT datagram that arrives within `wait_ms` of the last one, split into command lines.
  std::vector<std::string> at_lines(int wait_ms = 50) {
    std::vector<std::string> out;
    for (auto& d : at_datagrams(wait_ms)) {
      std::size_t s = 0;
      for (std::size_t i = 0; i < d.size(); ++i)
        if (d[i] == '\r') {
          out.push_back(d.substr(s, i - s));
          s = i + 1;
        }
      if (s < d.size()) out.push_back("UNTERMINATED:" + d.substr(s));
    }
    return out;
  }
  std::vector<std::string> at_datagrams(int wait_ms = 50) {
    std::vector<std::string> out;
    pollfd p{at_fd_, POLLIN, 0};
    while (poll(&p, 1, wait_ms) > 0) {
      char buf[2048];
      const ssize_t k = recv(at_fd_, buf, sizeof buf, 0);
      if (k > 0) out.emplace_back(buf, static_cast<std::size_t>(k));
      wait_ms = 5;
    }
    return out;
  }

 private:
  /// The descriptor of this process's UDP socket bound to the wake-ups' source address (the
  /// node's navdata socket), or -1.
  int node_socket() const {
    if (client_.sin_port == 0) return -1;
    DIR* dir = opendir("/proc/self/fd");
    if (dir == nullptr) return -1;
    int found = -1;
    while (dirent* e = readdir(dir)) {
      const int fd = std::atoi(e->d_name);
      if (fd <= 2 || fd == nav_fd_ || fd == at_fd_ || fd == dirfd(dir)) continue;
      sockaddr_in a{};
      socklen_t n = sizeof a;
      int type = 0;
      socklen_t tn = sizeof type;
      if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0 && a.sin_family == AF_INET &&
          a.sin_port == client_.sin_port && getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &tn) == 0 &&
          type == SOCK_DGRAM) {
        found = fd;
        break;
      }
    }
    closedir(dir);
    return found;
  }
  static std::uint32_t receive_queue_bytes(int fd) {
    std::uint32_t info[SK_MEMINFO_VARS] = {};
    socklen_t n = sizeof info;
    if (fd < 0 || getsockopt(fd, SOL_SOCKET, SO_MEMINFO, info, &n) != 0) return 0;
    return info[SK_MEMINFO_RMEM_ALLOC];
  }

  int nav_fd_ = -1, at_fd_ = -1, nav_port_ = 0, at_port_ = 0;
  sockaddr_in client_{};
};

/// A TCP server on an ephemeral loopback port that accepts one client and sends bytes to it.
class VideoServer {
 public:
  VideoServer() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a = loopback(0);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    listen(fd_, 1);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~VideoServer() {
    if (client_ >= 0) close(client_);
    close(fd_);
  }
  int port() const { return port_; }
  bool accept_client(int wait_ms = 500) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, wait_ms) <= 0) return false;
    client_ = accept(fd_, nullptr, nullptr);
    return client_ >= 0;
  }
  void send(const std::vector<std::uint8_t>& d) {
    std::size_t at = 0;
    while (at < d.size()) {
      const ssize_t k = ::send(client_, d.data() + at, d.size() - at, MSG_NOSIGNAL);
      if (k <= 0) return;
      at += static_cast<std::size_t>(k);
    }
  }
  void drop_client() {
    if (client_ >= 0) close(client_);
    client_ = -1;
  }

 private:
  int fd_ = -1, client_ = -1, port_ = 0;
};

}  // namespace dfg::ar_drone2::testing
