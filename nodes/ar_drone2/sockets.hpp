#pragma once
// Non-blocking IPv4 sockets (POSIX only): UDP for navdata and AT commands, a TCP client for the
// video stream. (nodes/tello has the same UDP socket; a node may not include another node, and
// a shared home for both, drivers/, is named in the README's open points.)
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dfg::ar_drone2 {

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
  bool send_to(const std::string& ip, int port, const void* data, std::size_t size);
  bool send_to(const std::string& ip, int port, const std::string& s) {
    return send_to(ip, port, s.data(), s.size());
  }
  /// One datagram, or std::nullopt when none is waiting.
  std::optional<std::vector<std::uint8_t>> receive();

 private:
  int fd_ = -1;
};

/// A TCP client that connects without blocking and reads what has arrived.
class TcpClient {
 public:
  TcpClient() = default;
  ~TcpClient();
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  /// Starts connecting; returns the error text, empty when under way or connected.
  std::string connect(const std::string& ip, int port);
  void close();
  bool is_open() const { return fd_ >= 0; }
  bool established() const { return fd_ >= 0 && established_; }
  /// True once the connection is established; sets `error` (and closes) when it failed.
  bool connected(std::string* error);
  enum class Read { kData, kNone, kClosed };
  /// Appends up to `max` bytes to `out`; kClosed on end of stream or error (then closed).
  Read read(std::vector<std::uint8_t>& out, std::size_t max, std::string* error);

 private:
  int fd_ = -1;
  bool established_ = false;
};

}  // namespace dfg::ar_drone2
