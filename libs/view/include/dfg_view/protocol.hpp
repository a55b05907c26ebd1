#pragma once
// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1"), the part a data source
// needs: the server's serverInfo, advertise, status and binary message data and time messages,
// and the client's subscribe and unsubscribe. Pure functions, so that parsing what a client
// sends is tested and fuzzed without a socket.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dfg::view::ws {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// A client message the server refuses; what() is the text of the error status it gets back.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Subscription {
  std::uint32_t id = 0;       ///< chosen by the client
  std::uint32_t channel = 0;  ///< an advertised channel id
};

struct ClientRequest {
  enum class Op { kSubscribe, kUnsubscribe };
  Op op = Op::kSubscribe;
  std::vector<Subscription> subscriptions;  ///< kSubscribe
  std::vector<std::uint32_t> unsubscribe;   ///< kUnsubscribe: subscription ids
};

/// At most this many entries in one subscribe or unsubscribe request.
inline constexpr std::size_t kMaxRequestEntries = 4096;

/// Parses a client's text message. Throws ProtocolError for text that is not a JSON object, has
/// no string "op", names an operation this server does not offer (client publishing,
/// parameters, services, ...), or whose fields are missing, of the wrong type, outside uint32,
/// or more than kMaxRequestEntries.
ClientRequest parse_client_text(std::string_view text);

struct AdvertisedChannel {
  std::uint32_t id = 0;
  std::string topic, encoding, schema_name, schema, schema_encoding;
};

std::string server_info(std::string_view name, std::string_view session_id,
                        const std::vector<std::string>& capabilities);
std::string advertise(const std::vector<AdvertisedChannel>& channels);
/// level: 0 info, 1 warning, 2 error.
std::string status(int level, std::string_view message);

/// Binary message data (opcode 0x01): subscription id, timestamp (ns), payload.
std::vector<std::uint8_t> message_data(std::uint32_t subscription, std::uint64_t timestamp,
                                       const std::uint8_t* payload, std::size_t size);
/// Binary time (opcode 0x02): the server's clock (ns), the time base of the messages.
std::vector<std::uint8_t> time_message(std::uint64_t timestamp);

}  // namespace dfg::view::ws
