#include "dfg_drivers/sockets.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace dfg::drivers {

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

bool UdpSocket::send_to(const std::string& ip, int port, const void* data, std::size_t size) {
  sockaddr_in a;
  if (fd_ < 0 || !make_addr(ip, port, a)) return false;
  return ::sendto(fd_, data, size, 0, reinterpret_cast<sockaddr*>(&a), sizeof a) ==
         static_cast<ssize_t>(size);
}

bool UdpSocket::set_receive_buffer(int bytes) {
  return fd_ >= 0 && setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) == 0;
}

std::optional<std::string> UdpSocket::receive() {
  if (fd_ < 0) return std::nullopt;
  char buf[65536];  // a datagram is read whole (navdata is at most 4 KB, Tello state ~200 B)
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n < 0) return std::nullopt;
  return std::string(buf, static_cast<std::size_t>(n));
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t size) {
  if (fd_ < 0) return -1;
  const ssize_t n = ::recv(fd_, buf, size, 0);
  return n < 0 ? -1 : static_cast<long>(n);
}

TcpClient::~TcpClient() { close(); }

void TcpClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  established_ = false;
}

std::string TcpClient::connect(const std::string& ip, int port) {
  close();
  sockaddr_in a;
  if (!make_addr(ip, port, a)) return "bad IPv4 address '" + ip + "'";
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("socket: ") + std::strerror(errno);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    established_ = true;
  } else if (errno != EINPROGRESS) {
    std::string e = "connect " + ip + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return e;
  }
  return {};
}

bool TcpClient::connected(std::string* error) {
  if (fd_ < 0) return false;
  if (established_) return true;
  pollfd p{fd_, POLLOUT, 0};
  if (::poll(&p, 1, 0) <= 0) return false;  // still connecting
  int err = 0;
  socklen_t n = sizeof err;
  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &n);
  if (err != 0) {
    if (error) *error = std::string("connect: ") + std::strerror(err);
    close();
    return false;
  }
  established_ = true;
  return true;
}

TcpClient::Read TcpClient::read(std::vector<std::uint8_t>& out, std::size_t max,
                                std::string* error) {
  if (!connected(error)) return fd_ < 0 ? Read::kClosed : Read::kNone;
  std::size_t got = 0;
  while (got < max) {
    std::uint8_t buf[16384];
    const ssize_t n = ::recv(fd_, buf, std::min(sizeof buf, max - got), 0);
    if (n > 0) {
      out.insert(out.end(), buf, buf + n);
      got += static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) {
      if (error) *error = "end of stream";
      close();
      return got ? Read::kData : Read::kClosed;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK) break;
    if (errno == EINTR) continue;
    if (error) *error = std::string("recv: ") + std::strerror(errno);
    close();
    return got ? Read::kData : Read::kClosed;
  }
  return got ? Read::kData : Read::kNone;
}

}  // namespace dfg::drivers
