// The live view's server against a WebSocket client on the loopback: the protocol's handshake
// and messages, subscriptions, a client's bad requests answered to it alone, and a client that
// never reads losing messages (counted) while write() never waits for it.
#include "dfg_view/view_server.hpp"

#define ASIO_STANDALONE
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "dfg_view/protocol.hpp"
#include "dfg_view/ros2_types.hpp"

namespace dfg::view {
namespace {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;
using nlohmann::json;

/// A client on its own thread that keeps every text and binary message it receives.
class TestClient {
 public:
  explicit TestClient(std::uint16_t port, const std::string& subprotocol = ws::kSubprotocol) {
    c_.clear_access_channels(websocketpp::log::alevel::all);
    c_.clear_error_channels(websocketpp::log::elevel::all);
    c_.init_asio();
    c_.set_open_handler([this](websocketpp::connection_hdl) { set([this] { open_ = true; }); });
    c_.set_fail_handler([this](websocketpp::connection_hdl) { set([this] { failed_ = true; }); });
    c_.set_close_handler([this](websocketpp::connection_hdl) { set([this] { closed_ = true; }); });
    c_.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr m) {
      set([&] {
        if (m->get_opcode() == websocketpp::frame::opcode::text)
          texts_.push_back(json::parse(m->get_payload()));
        else
          binaries_.emplace_back(m->get_payload().begin(), m->get_payload().end());
      });
    });
    websocketpp::lib::error_code ec;
    con_ = c_.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/", ec);
    EXPECT_FALSE(ec) << ec.message();
    con_->add_subprotocol(subprotocol, ec);
    c_.connect(con_);
    thread_ = std::thread([this] { c_.run(); });
  }
  ~TestClient() {
    websocketpp::lib::error_code ec;
    if (open_ && !closed_) c_.close(con_, websocketpp::close::status::normal, "bye", ec);
    c_.stop();
    thread_.join();
  }
  bool wait_open() {
    return wait([this] { return open_ || failed_; }) && open_;
  }
  bool failed() {
    return wait([this] { return failed_ || open_; }) && failed_;
  }
  bool closed() {
    return wait([this] { return closed_; });
  }

  void send(const std::string& text) {
    websocketpp::lib::error_code ec;
    c_.send(con_, text, websocketpp::frame::opcode::text, ec);
    EXPECT_FALSE(ec);
  }
  /// The first text message with op `op` after `from`, waiting for it.
  json text(const std::string& op, std::size_t from = 0) {
    json found;
    wait([&] {
      for (std::size_t k = from; k < texts_.size(); ++k)
        if (texts_[k]["op"] == op) {
          found = texts_[k];
          return true;
        }
      return false;
    });
    return found;
  }
  std::size_t text_count() {
    std::lock_guard<std::mutex> lock(mu_);
    return texts_.size();
  }
  std::vector<std::vector<std::uint8_t>> binaries(std::size_t at_least) {
    wait([&] { return binaries_.size() >= at_least; });
    std::lock_guard<std::mutex> lock(mu_);
    return binaries_;
  }
  void pause_reading() { con_->pause_reading(); }

 private:
  template <class F>
  void set(F f) {
    std::lock_guard<std::mutex> lock(mu_);
    f();
    cv_.notify_all();
  }
  template <class P>
  bool wait(P p) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, std::chrono::seconds(5), p);
  }
  WsClient c_;
  WsClient::connection_ptr con_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false, failed_ = false, closed_ = false;
  std::deque<json> texts_;
  std::vector<std::vector<std::uint8_t>> binaries_;
};

/// Polls `done` for up to 2 s (the server's thread applies a client's request after it arrives);
/// true once it holds.
template <class F>
bool eventually(F done) {
  for (int k = 0; k < 200; ++k) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

ServerOptions any_port() {
  ServerOptions o;
  o.port = 0;
  return o;
}

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return b[at] | b[at + 1] << 8 | b[at + 2] << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}

TEST(ViewServer, AdvertisesSubscribesAndSends) {
  ViewServer server(any_port());
  const auto a = server.add_channel({"/source/image", &ros2::compressed_image_schema()});
  const auto b = server.add_channel({"/height", &ros2::float64_schema()});
  server.start();
  ASSERT_NE(server.port(), 0);
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_open());
  json info = client.text("serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  json adv = client.text("advertise");
  ASSERT_EQ(adv["channels"].size(), 2u);
  EXPECT_EQ(adv["channels"][1]["topic"], "/height");
  EXPECT_EQ(adv["channels"][1]["encoding"], "cdr");
  EXPECT_EQ(adv["channels"][1]["schemaName"], "std_msgs/msg/Float64");
  EXPECT_FALSE(server.wants(a));

  client.send(R"({"op":"subscribe","subscriptions":[{"id":11,"channelId":1}]})");
  eventually([&] { return server.wants(b); });
  ASSERT_TRUE(server.wants(b));
  EXPECT_FALSE(server.wants(a));  // only what is subscribed costs anything
  server.write(b, 5, 5, ros2::float64(2.5));
  auto got = client.binaries(1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0][0], 0x01);
  EXPECT_EQ(le32(got[0], 1), 11u);  // the client's subscription id
  EXPECT_EQ(got[0].size(), 13u + 12u);

  client.send(R"({"op":"unsubscribe","subscriptionIds":[11]})");
  eventually([&] { return !server.wants(b); });
  EXPECT_FALSE(server.wants(b));
  EXPECT_EQ(server.stats().sent, 1u);
}

std::uint64_t le64(const std::vector<std::uint8_t>& b, std::size_t at) {
  return le32(b, at) | static_cast<std::uint64_t>(le32(b, at + 4)) << 32;
}

// The protocol: a message's timestamp is its receive time, from the same source as the time
// messages. A client that connects gets the time at once: Lichtblick takes the time it has when
// it learns of the server as the start of its timeline, and without it plots on the wall clock
// ran from 0 (1970) to now.
TEST(ViewServer, TellsTheTimeOnConnectAndStampsMessagesWithTheRunsClock) {
  ViewServer server(any_port());
  const auto ch = server.add_channel({"/height", &ros2::float64_schema()});
  server.start();
  const Nanos start = 1'798'000'000'000'000'000;  // a wall clock's epoch nanoseconds
  server.tick(start);                             // before any client
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_open());
  client.text("advertise");
  auto got = client.binaries(1);
  ASSERT_GE(got.size(), 1u);
  ASSERT_EQ(got[0].size(), 9u);
  EXPECT_EQ(got[0][0], 0x02);  // time
  EXPECT_EQ(le64(got[0], 1), static_cast<std::uint64_t>(start));

  client.send(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":0}]})");
  ASSERT_TRUE(eventually([&] { return server.wants(ch); }));
  // stamped 0 (a message's own stamp can be anything), published at start + 1 s
  server.write(ch, 0, start + 1'000'000'000, ros2::float64(1.0));
  std::vector<std::uint8_t> data;
  ASSERT_TRUE(eventually([&] {
    for (const auto& b : client.binaries(2))
      if (b[0] == 0x01) data = b;
    return !data.empty();
  }));
  EXPECT_EQ(le64(data, 5), static_cast<std::uint64_t>(start + 1'000'000'000));
}

TEST(ViewServer, BadRequestsGetAnErrorStatusAndHarmNothing) {
  ViewServer server(any_port());
  const auto ch = server.add_channel({"/height", &ros2::float64_schema()});
  server.start();
  TestClient bad(server.port());
  TestClient good(server.port());
  ASSERT_TRUE(bad.wait_open());
  ASSERT_TRUE(good.wait_open());
  good.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})");

  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{nope", "not JSON"},
      {R"({"op":"clientPublish"})", "unsupported operation"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})", "no channel 99"},
      {R"({"op":"unsubscribe","subscriptionIds":[5]})", "no subscription 5"},
  };
  for (const auto& [text, expect] : cases) {
    const std::size_t before = bad.text_count();
    bad.send(text);
    json st = bad.text("status", before);
    ASSERT_FALSE(st.is_null()) << text;
    EXPECT_EQ(st["level"], 2);
    EXPECT_NE(st["message"].get<std::string>().find(expect), std::string::npos) << st["message"];
  }
  // Thousands of subscriptions to the one channel: one is taken, the rest refused.
  std::string many = R"({"op":"subscribe","subscriptions":[)";
  for (int k = 0; k < 3000; ++k)
    many += (k ? "," : "") + std::string("{\"id\":") + std::to_string(k) + ",\"channelId\":0}";
  many += "]}";
  const std::size_t before = bad.text_count();
  bad.send(many);
  json st = bad.text("status", before);
  EXPECT_NE(st["message"].get<std::string>().find("already subscribed"), std::string::npos);

  eventually([&] { return server.stats().bad_requests >= 5; });
  EXPECT_EQ(server.stats().bad_requests, 5u);
  server.write(ch, 1, 1, ros2::float64(1));
  EXPECT_EQ(good.binaries(1).size(), 1u);  // the other client is served as before
  EXPECT_EQ(good.text_count(), 2u);        // and heard nothing of the bad one's errors
}

TEST(ViewServer, AnOversizedMessageClosesThatClientOnly) {
  ServerOptions o = any_port();
  o.max_message_size = 64 << 10;
  ViewServer server(o);
  const auto ch = server.add_channel({"/height", &ros2::float64_schema()});
  server.start();
  TestClient big(server.port());
  TestClient good(server.port());
  ASSERT_TRUE(big.wait_open());
  ASSERT_TRUE(good.wait_open());
  good.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})");
  big.send(std::string(128 << 10, ' '));
  EXPECT_TRUE(big.closed());
  eventually([&] { return server.wants(ch); });
  server.write(ch, 1, 1, ros2::float64(1));
  EXPECT_EQ(good.binaries(1).size(), 1u);
}

TEST(ViewServer, AClientWithoutTheProtocolIsRefused) {
  ViewServer server(any_port());
  server.add_channel({"/height", &ros2::float64_schema()});
  server.start();
  TestClient other(server.port(), "some.other.protocol");
  EXPECT_TRUE(other.failed());
  EXPECT_EQ(server.stats().clients_connected, 0u);
}

TEST(ViewServer, AClientThatNeverReadsLosesMessagesAndNeverBlocksTheWriter) {
  ServerOptions o = any_port();
  o.max_client_buffer = 256 << 10;
  ViewServer server(o);
  const auto ch = server.add_channel({"/source/image", &ros2::compressed_image_schema()});
  server.start();
  TestClient slow(server.port());
  ASSERT_TRUE(slow.wait_open());
  slow.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})");
  eventually([&] { return server.wants(ch); });
  slow.pause_reading();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::vector<std::uint8_t> big(200 << 10, 7);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 400; ++k) server.write(ch, k, k, big);  // 80 MB offered
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // write() only hands over: 400 calls never wait for the socket. (Bounded generously: this
  // asserts "does not block on a client", not a speed.)
  EXPECT_LT(s, 5.0);
  for (int k = 0; k < 500; ++k) {
    const auto st = server.stats();
    if (st.sent + st.dropped_slow + st.dropped_pending >= 400) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto st = server.stats();
  EXPECT_EQ(st.sent + st.dropped_slow + st.dropped_pending, 400u);
  EXPECT_GT(st.dropped_slow + st.dropped_pending, 300u);
  EXPECT_LT(st.sent, 100u);
}

}  // namespace
}  // namespace dfg::view
