#pragma once
// The live view: a Foxglove WebSocket server (foxglove.websocket.v1) on websocketpp + asio, one
// thread of its own. Clients get the server's info and every channel at connection, subscribe
// and unsubscribe at will, and receive the messages of their subscriptions. Nothing a client
// does reaches the graph: messages are handed to the server's thread, a client whose socket
// buffer holds more than `max_client_buffer` bytes loses messages (counted per client and in
// stats()), and a message that finds `max_pending` others still waiting for the server's thread
// is dropped (counted). A client's malformed or unsupported request gets an error status; the
// other clients and the graph see nothing of it.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dfg_view/view_sink.hpp"

namespace dfg::view {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< only this machine unless told otherwise
  std::uint16_t port = 8765;          ///< 0: any free port (see port())
  std::string name = "dfg";
  // Bytes queued on one client's socket: about 1.5 s of a flight's view, so that a client
  // that cannot keep up drops messages rather than lagging ever further behind.
  std::size_t max_client_buffer = 2u << 20;
  std::size_t max_pending = 256;            ///< messages waiting for the server's thread
  std::size_t max_message_size = 1u << 20;  ///< a client's message, bytes
};

struct ServerStats {
  std::uint64_t clients_connected = 0;  ///< since start
  std::uint64_t clients_now = 0;
  std::uint64_t sent = 0;             ///< message data frames sent
  std::uint64_t dropped_slow = 0;     ///< not sent: the client's buffer was full
  std::uint64_t dropped_pending = 0;  ///< not sent: the server's thread was behind
  std::uint64_t bad_requests = 0;     ///< client messages answered with an error status
};

class ViewServer final : public ViewSink {
 public:
  /// Binds and listens at once (throws std::runtime_error naming the address and port when it
  /// cannot), serving from its own thread. Channels are added before start().
  explicit ViewServer(ServerOptions options);
  ~ViewServer() override;
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  std::uint32_t add_channel(const ChannelSpec& channel) override;
  /// Starts accepting clients; the channel list is fixed from here on.
  void start();
  bool wants(std::uint32_t channel) const override;
  void write(std::uint32_t channel, Nanos stamp, Nanos log_time,
             std::vector<std::uint8_t> bytes) override;
  void tick(Nanos now) override;
  /// Closes every connection and stops the thread. Idempotent.
  void stop();

  std::uint16_t port() const;
  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfg::view
