#pragma once
// Non-blocking IPv4 sockets (POSIX only) for the real-drone nodes: UDP for commands, state,
// navdata and the Tello's video, a TCP client for the AR.Drone's video stream.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dfg::drivers {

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
  /// Asks for a kernel receive buffer of `bytes` (capped by net.core.rmem_max); false on error.
  bool set_receive_buffer(int bytes);
  /// Sends one datagram to ip:port; false on error.
  bool send_to(const std::string& ip, int port, const void* data, std::size_t size);
  bool send_to(const std::string& ip, int port, const std::string& s) {
    return send_to(ip, port, s.data(), s.size());
  }
  /// One datagram (read whole, up to 64 KiB), or std::nullopt when none is waiting.
  std::optional<std::string> receive();
  /// One datagram into `buf` (up to `size` bytes); its length, or -1 when none is waiting.
  long receive(std::uint8_t* buf, std::size_t size);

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

}  // namespace dfg::drivers
