#pragma once
// A non-blocking IPv4 UDP socket (POSIX only).
#include <cstddef>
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
  /// Asks for a kernel receive buffer of `bytes` (capped by net.core.rmem_max); false on error.
  bool set_receive_buffer(int bytes);
  /// Sends to ip:port; false on error.
  bool send_to(const std::string& ip, int port, const std::string& data);
  /// One datagram, or std::nullopt when none is waiting.
  std::optional<std::string> receive();
  /// One datagram into `buf` (up to `size` bytes); its length, or -1 when none is waiting.
  long receive(std::uint8_t* buf, std::size_t size);

 private:
  int fd_ = -1;
};

}  // namespace dfg::tello
