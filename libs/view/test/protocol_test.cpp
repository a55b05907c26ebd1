// The Foxglove WebSocket protocol's messages: what a client may send, parsed or refused with a
// reason; what the server sends, byte for byte where it is binary.
#include "dfg_view/protocol.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cdr_reader.hpp"
#include "dfg_view/cdr_writer.hpp"

namespace dfg::view {
namespace {

using ws::ClientRequest;
using ws::parse_client_text;
using ws::ProtocolError;

std::string refusal(const std::string& text) {
  try {
    parse_client_text(text);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Protocol, ParsesSubscribeAndUnsubscribe) {
  auto r = parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":5}]})");
  ASSERT_EQ(r.op, ClientRequest::Op::kSubscribe);
  ASSERT_EQ(r.subscriptions.size(), 2u);
  EXPECT_EQ(r.subscriptions[1].id, 7u);
  EXPECT_EQ(r.subscriptions[1].channel, 5u);
  r = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0, 4294967295]})");
  ASSERT_EQ(r.op, ClientRequest::Op::kUnsubscribe);
  EXPECT_EQ(r.unsubscribe, (std::vector<std::uint32_t>{0, 4294967295u}));
}

TEST(Protocol, RefusesWhatIsNotARequestWithTheReason) {
  EXPECT_EQ(refusal("{\"op\":"), "not JSON");
  EXPECT_EQ(refusal("[1,2]"), "a message must be a JSON object");
  EXPECT_EQ(refusal(R"({"subscriptions":[]})"), "a message must have a string \"op\"");
  EXPECT_EQ(refusal(R"({"op":7})"), "a message must have a string \"op\"");
  EXPECT_NE(refusal(R"({"op":"getParameters","parameterNames":[]})")
                .find("unsupported operation \"getParameters\""),
            std::string::npos);
  EXPECT_EQ(refusal(R"({"op":"subscribe"})"), "subscribe: \"subscriptions\" must be an array");
  EXPECT_EQ(refusal(R"({"op":"subscribe","subscriptions":[3]})"),
            "subscribe: each subscription must be an object");
  EXPECT_EQ(refusal(R"({"op":"subscribe","subscriptions":[{"id":1}]})"),
            "subscribe: each subscription needs \"id\" and \"channelId\"");
  EXPECT_EQ(refusal(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":0}]})"),
            "subscribe: id must be from 0 to 4294967295");
  EXPECT_EQ(refusal(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":0}]})"),
            "subscribe: id must be from 0 to 4294967295");
  EXPECT_EQ(refusal(R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":0}]})"),
            "subscribe: id must be an integer");
  EXPECT_EQ(refusal(R"({"op":"unsubscribe","subscriptionIds":[1.5]})"),
            "unsubscribe: subscription id must be an integer");
}

TEST(Protocol, BoundsTheEntriesOfOneRequest) {
  std::string many = R"({"op":"unsubscribe","subscriptionIds":[0)";
  for (std::size_t k = 1; k <= ws::kMaxRequestEntries; ++k) many += "," + std::to_string(k);
  many += "]}";
  EXPECT_NE(refusal(many).find("more than 4096 entries"), std::string::npos);
}

TEST(Protocol, ServerMessagesAreTheSpecsJson) {
  auto info = nlohmann::json::parse(ws::server_info("dfg", "42", {"time"}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], nlohmann::json::array({"time"}));
  EXPECT_EQ(info["sessionId"], "42");
  auto adv = nlohmann::json::parse(
      ws::advertise({{3, "/a/b", "cdr", "std_msgs/msg/Float64", "float64 data\n", "ros2msg"}}));
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "ros2msg");
  // A status quoting invalid UTF-8 from a client still serializes.
  auto st = nlohmann::json::parse(ws::status(2, std::string("bad \xff byte")));
  EXPECT_EQ(st["level"], 2);
}

TEST(Protocol, BinaryFramesAreLittleEndian) {
  const std::uint8_t payload[] = {9, 8};
  auto f = ws::message_data(0x01020304u, 0x1122334455667788ull, payload, 2);
  EXPECT_EQ(f, (std::vector<std::uint8_t>{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                          0x44, 0x33, 0x22, 0x11, 9, 8}));
  auto t = ws::time_message(1);
  EXPECT_EQ(t, (std::vector<std::uint8_t>{0x02, 1, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(CdrWriter, AlignsFromTheEndOfTheHeader) {
  CdrWriter w;
  w.u8(1);
  w.f64(2.5);
  w.string("ab");
  w.u8(3);
  w.u32(4);
  w.time(-1);  // one nanosecond before the epoch: sec -1, nanosec 999999999
  const auto& b = w.data();
  ASSERT_EQ(b.size(), 4u + 8 + 8 + 4 + 3 + 1 + 4 + 4 + 4);
  EXPECT_EQ(b[5], 0);  // padding after the u8
  test::CdrReader r(b);
  EXPECT_EQ(r.get<std::uint8_t>(), 1);
  EXPECT_EQ(r.get<double>(), 2.5);
  EXPECT_EQ(r.str(), "ab");
  EXPECT_EQ(r.get<std::uint8_t>(), 3);
  EXPECT_EQ(r.get<std::uint32_t>(), 4u);
  EXPECT_EQ(r.get<std::int32_t>(), -1);
  EXPECT_EQ(r.get<std::uint32_t>(), 999999999u);
  EXPECT_TRUE(r.at_end());
}

}  // namespace
}  // namespace dfg::view
