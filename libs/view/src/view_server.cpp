#include "dfg_view/view_server.hpp"

// websocketpp on standalone asio (Debian's libwebsocketpp-dev + libasio-dev), no TLS: the view
// binds to the loopback address unless told otherwise.
#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dfg_view/protocol.hpp"

namespace dfg::view {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

struct Client {
  Handle hdl;
  std::map<std::uint32_t, std::uint32_t> channel_of;  ///< subscription id -> channel
  std::map<std::uint32_t, std::uint32_t> sub_of;      ///< channel -> subscription id
  std::uint64_t dropped = 0;
};

}  // namespace

struct ViewServer::Impl {
  ServerOptions o;
  Server server;
  std::thread thread;
  std::atomic<bool> started{false}, stopped{false};
  std::vector<ws::AdvertisedChannel> channels;
  // Subscribers per channel: written on the server's thread, read by wants() from any thread.
  std::unique_ptr<std::atomic<int>[]> subscribers;
  std::map<const void*, Client> clients;  // the server's thread only (keyed by connection)
  std::string session_id;
  std::atomic<std::uint64_t> connected{0}, now_clients{0}, sent{0}, dropped_slow{0},
      dropped_pending{0}, bad{0};
  std::atomic<std::size_t> pending{0};
  std::atomic<bool> any_client{false};
  std::atomic<Nanos> latest_time{-1};  // the last tick()'s, for a client that connects after it

  Client* client(const Handle& h) {
    auto it = clients.find(h.lock().get());
    return it == clients.end() ? nullptr : &it->second;
  }

  void send_text(const Handle& h, const std::string& text) {
    websocketpp::lib::error_code ec;
    server.send(h, text, websocketpp::frame::opcode::text, ec);
  }

  void refuse(const Handle& h, const std::string& why) {
    ++bad;
    send_text(h, ws::status(2, why));
  }

  void on_open(const Handle& h) {
    Client c;
    c.hdl = h;
    clients[h.lock().get()] = c;
    ++connected;
    now_clients = clients.size();
    any_client = true;
    send_text(h, ws::server_info(o.name, session_id, {"time"}));
    send_text(h, ws::advertise(channels));
    // The time at once: a client that has to wait for the next tick starts its timeline at 0.
    if (const Nanos t = latest_time; t >= 0) {
      const auto frame = ws::time_message(static_cast<std::uint64_t>(t));
      websocketpp::lib::error_code ec;
      server.send(h, frame.data(), frame.size(), websocketpp::frame::opcode::binary, ec);
    }
  }

  void on_close(const Handle& h) {
    auto it = clients.find(h.lock().get());
    if (it == clients.end()) return;
    for (const auto& [ch, sub] : it->second.sub_of) --subscribers[ch];
    clients.erase(it);
    now_clients = clients.size();
    any_client = !clients.empty();
  }

  void on_message(const Handle& h, Server::message_ptr msg) {
    Client* c = client(h);
    if (!c) return;
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      refuse(h, "binary client messages are not supported (no clientPublish capability)");
      return;
    }
    ws::ClientRequest r;
    try {
      r = ws::parse_client_text(msg->get_payload());
    } catch (const ws::ProtocolError& e) {
      refuse(h, e.what());
      return;
    }
    std::string errors;
    if (r.op == ws::ClientRequest::Op::kSubscribe) {
      for (const auto& s : r.subscriptions) {
        if (s.channel >= channels.size()) {
          errors += "no channel " + std::to_string(s.channel) + "; ";
        } else if (c->channel_of.count(s.id)) {
          errors += "subscription id " + std::to_string(s.id) + " is in use; ";
        } else if (c->sub_of.count(s.channel)) {
          errors += "channel " + std::to_string(s.channel) + " is already subscribed; ";
        } else {
          c->channel_of[s.id] = s.channel;
          c->sub_of[s.channel] = s.id;
          ++subscribers[s.channel];
        }
      }
    } else {
      for (std::uint32_t id : r.unsubscribe) {
        auto it = c->channel_of.find(id);
        if (it == c->channel_of.end()) {
          errors += "no subscription " + std::to_string(id) + "; ";
          continue;
        }
        --subscribers[it->second];
        c->sub_of.erase(it->second);
        c->channel_of.erase(it);
      }
    }
    if (!errors.empty()) refuse(h, errors.substr(0, errors.size() - 2));
  }

  void deliver(std::uint32_t channel, Nanos stamp, const std::vector<std::uint8_t>& bytes) {
    for (auto& [key, c] : clients) {
      auto it = c.sub_of.find(channel);
      if (it == c.sub_of.end()) continue;
      websocketpp::lib::error_code ec;
      auto con = server.get_con_from_hdl(c.hdl, ec);
      if (ec) continue;
      if (con->get_buffered_amount() > o.max_client_buffer) {
        ++c.dropped;
        ++dropped_slow;
        continue;
      }
      auto frame =
          ws::message_data(it->second, static_cast<std::uint64_t>(std::max<Nanos>(stamp, 0)),
                           bytes.data(), bytes.size());
      con->send(frame.data(), frame.size(), websocketpp::frame::opcode::binary);
      ++sent;
    }
  }
};

ViewServer::ViewServer(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.o = std::move(options);
  d.session_id = std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count());
  auto& s = d.server;
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  s.init_asio();
  s.set_reuse_addr(true);
  s.set_max_message_size(d.o.max_message_size);
  Impl* p = impl_.get();
  s.set_validate_handler([p](Handle h) {
    websocketpp::lib::error_code ec;
    auto con = p->server.get_con_from_hdl(h, ec);
    if (ec) return false;
    const auto& asked = con->get_requested_subprotocols();
    if (std::find(asked.begin(), asked.end(), ws::kSubprotocol) == asked.end()) {
      con->set_status(websocketpp::http::status_code::bad_request,
                      std::string("this server speaks ") + ws::kSubprotocol);
      return false;
    }
    con->select_subprotocol(ws::kSubprotocol, ec);
    return !ec;
  });
  s.set_open_handler([p](Handle h) { p->on_open(h); });
  s.set_close_handler([p](Handle h) { p->on_close(h); });
  s.set_fail_handler([p](Handle h) { p->on_close(h); });
  s.set_message_handler([p](Handle h, Server::message_ptr m) { p->on_message(h, std::move(m)); });
  websocketpp::lib::error_code ec;
  asio::error_code aec;
  const auto address = asio::ip::make_address(d.o.address, aec);
  if (aec) throw std::runtime_error("view: bad address '" + d.o.address + "': " + aec.message());
  s.listen(asio::ip::tcp::endpoint(address, d.o.port), ec);
  if (ec)
    throw std::runtime_error("view: cannot listen on " + d.o.address + ":" +
                             std::to_string(d.o.port) + ": " + ec.message());
}

ViewServer::~ViewServer() { stop(); }

std::uint32_t ViewServer::add_channel(const ChannelSpec& channel) {
  auto& d = *impl_;
  if (d.started) throw std::logic_error("ViewServer::add_channel() after start()");
  const auto id = static_cast<std::uint32_t>(d.channels.size());
  d.channels.push_back(
      {id, channel.topic, "cdr", channel.schema->name, channel.schema->text, "ros2msg"});
  return id;
}

void ViewServer::start() {
  auto& d = *impl_;
  if (d.started) return;
  d.started = true;
  d.subscribers = std::make_unique<std::atomic<int>[]>(std::max<std::size_t>(d.channels.size(), 1));
  for (std::size_t k = 0; k < d.channels.size(); ++k) d.subscribers[k] = 0;
  websocketpp::lib::error_code ec;
  d.server.start_accept(ec);
  if (ec) throw std::runtime_error("view: cannot accept connections: " + ec.message());
  d.thread = std::thread([p = impl_.get()] {
    try {
      p->server.run();
    } catch (const std::exception&) {
      // An exception out of asio ends the view, never the graph.
    }
  });
}

bool ViewServer::wants(std::uint32_t channel) const {
  const auto& d = *impl_;
  return d.started && !d.stopped && channel < d.channels.size() && d.subscribers[channel] > 0;
}

// The message data's timestamp is its receive time (the protocol's words), from the same clock
// as the time messages (tick): the run's clock when the graph published it, not the message's
// own stamp (an image's is its capture, earlier), so that the client's timeline and its
// messages agree.
void ViewServer::write(std::uint32_t channel, Nanos /*stamp*/, Nanos log_time,
                       std::vector<std::uint8_t> bytes) {
  auto& d = *impl_;
  if (!d.started || d.stopped) return;
  if (d.pending.fetch_add(1) >= d.o.max_pending) {
    --d.pending;
    ++d.dropped_pending;
    return;
  }
  auto shared = std::make_shared<std::vector<std::uint8_t>>(std::move(bytes));
  asio::post(d.server.get_io_service(), [p = impl_.get(), channel, log_time, shared] {
    --p->pending;
    p->deliver(channel, log_time, *shared);
  });
}

void ViewServer::tick(Nanos now) {
  auto& d = *impl_;
  d.latest_time = std::max<Nanos>(now, 0);
  if (!d.started || d.stopped || !d.any_client) return;
  asio::post(d.server.get_io_service(), [p = impl_.get(), now] {
    const auto frame = ws::time_message(static_cast<std::uint64_t>(std::max<Nanos>(now, 0)));
    for (auto& [key, c] : p->clients) {
      websocketpp::lib::error_code ec;
      p->server.send(c.hdl, frame.data(), frame.size(), websocketpp::frame::opcode::binary, ec);
    }
  });
}

void ViewServer::stop() {
  auto& d = *impl_;
  if (d.stopped) return;
  d.stopped = true;
  if (!d.started) return;
  // Close every connection politely (going away), then stop the loop; a client that does not
  // answer the close within a short while is cut.
  std::mutex mu;
  std::condition_variable cv;
  bool closing_sent = false;
  asio::post(d.server.get_io_service(), [&] {
    websocketpp::lib::error_code ec;
    d.server.stop_listening(ec);
    for (auto& [key, c] : d.clients)
      d.server.close(c.hdl, websocketpp::close::status::going_away, "dfg run ended", ec);
    std::lock_guard<std::mutex> lock(mu);
    closing_sent = true;
    cv.notify_all();
  });
  {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait_for(lock, std::chrono::seconds(1), [&] { return closing_sent; });
  }
  for (int k = 0; k < 20 && d.now_clients > 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  d.server.stop();
  if (d.thread.joinable()) d.thread.join();
}

std::uint16_t ViewServer::port() const {
  websocketpp::lib::error_code ec;
  auto ep = impl_->server.get_local_endpoint(ec);
  return ec ? 0 : ep.port();
}

ServerStats ViewServer::stats() const {
  const auto& d = *impl_;
  ServerStats s;
  s.clients_connected = d.connected;
  s.clients_now = d.now_clients;
  s.sent = d.sent;
  s.dropped_slow = d.dropped_slow;
  s.dropped_pending = d.dropped_pending;
  s.bad_requests = d.bad;
  return s;
}

}  // namespace dfg::view
