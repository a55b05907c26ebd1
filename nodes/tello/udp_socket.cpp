#include "udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dfg::tello {

static bool make_addr(const std::string& ip, int port, sockaddr_in& a) {
  std::memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return inet_pton(AF_INET, ip.c_str(), &a.sin_addr) == 1;
}

UdpSocket::~UdpSocket() { close(); }

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string UdpSocket::open(const std::string& ip, int port) {
  close();
  sockaddr_in a;
  if (!make_addr(ip, port, a)) return "bad IPv4 address '" + ip + "'";
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("socket: ") + std::strerror(errno);
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::string e = "bind " + ip + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return e;
  }
  return {};
}

int UdpSocket::local_port() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return -1;
  return ntohs(a.sin_port);
}

bool UdpSocket::set_receive_buffer(int bytes) {
  return fd_ >= 0 && setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) == 0;
}

bool UdpSocket::send_to(const std::string& ip, int port, const std::string& data) {
  sockaddr_in a;
  if (fd_ < 0 || !make_addr(ip, port, a)) return false;
  return ::sendto(fd_, data.data(), data.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a) ==
         static_cast<ssize_t>(data.size());
}

std::optional<std::string> UdpSocket::receive() {
  if (fd_ < 0) return std::nullopt;
  char buf[2048];
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n < 0) return std::nullopt;
  return std::string(buf, static_cast<std::size_t>(n));
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t size) {
  if (fd_ < 0) return -1;
  const ssize_t n = ::recv(fd_, buf, size, 0);
  return n < 0 ? -1 : static_cast<long>(n);
}

}  // namespace dfg::tello
