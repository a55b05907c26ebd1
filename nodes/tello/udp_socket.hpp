#pragma once
// A non-blocking IPv4 UDP socket (POSIX only).
#include <cstdint>
#include <optional>
#include <string>

namespace dfg::tello {

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Binds to ip:port (port 0: ephemeral); returns the error text, empty on success.
  std::string open(const std::string& ip, int port);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int local_port() const;
  /// Sends to ip:port; false on error.
  bool send_to(const std::string& ip, int port, const std::string& data);
  /// One datagram, or std::nullopt when none is waiting.
  std::optional<std::string> receive();

 private:
  int fd_ = -1;
};

}  // namespace dfg::tello
