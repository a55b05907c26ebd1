#include "dfg_view/protocol.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace dfg::view::ws {

namespace {

using nlohmann::json;

std::uint32_t as_u32(const json& v, const char* what) {
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw ProtocolError(std::string(what) + " must be an integer");
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max())
      throw ProtocolError(std::string(what) + " must be from 0 to 4294967295");
    return static_cast<std::uint32_t>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i > std::numeric_limits<std::uint32_t>::max())
    throw ProtocolError(std::string(what) + " must be from 0 to 4294967295");
  return static_cast<std::uint32_t>(i);
}

const json& array_field(const json& j, const char* name, const std::string& op) {
  auto it = j.find(name);
  if (it == j.end() || !it->is_array())
    throw ProtocolError(op + ": \"" + name + "\" must be an array");
  if (it->size() > kMaxRequestEntries)
    throw ProtocolError(op + ": more than " + std::to_string(kMaxRequestEntries) + " entries");
  return *it;
}

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

}  // namespace

ClientRequest parse_client_text(std::string_view text) {
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw ProtocolError("not JSON");
  if (!j.is_object()) throw ProtocolError("a message must be a JSON object");
  auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string())
    throw ProtocolError("a message must have a string \"op\"");
  const std::string op = op_it->get<std::string>();
  ClientRequest r;
  if (op == "subscribe") {
    r.op = ClientRequest::Op::kSubscribe;
    for (const auto& s : array_field(j, "subscriptions", op)) {
      if (!s.is_object()) throw ProtocolError("subscribe: each subscription must be an object");
      auto id = s.find("id");
      auto ch = s.find("channelId");
      if (id == s.end() || ch == s.end())
        throw ProtocolError("subscribe: each subscription needs \"id\" and \"channelId\"");
      r.subscriptions.push_back(
          {as_u32(*id, "subscribe: id"), as_u32(*ch, "subscribe: channelId")});
    }
    return r;
  }
  if (op == "unsubscribe") {
    r.op = ClientRequest::Op::kUnsubscribe;
    for (const auto& s : array_field(j, "subscriptionIds", op))
      r.unsubscribe.push_back(as_u32(s, "unsubscribe: subscription id"));
    return r;
  }
  throw ProtocolError("unsupported operation \"" + op +
                      "\" (this server offers subscribe and unsubscribe only)");
}

std::string server_info(std::string_view name, std::string_view session_id,
                        const std::vector<std::string>& capabilities) {
  return json{{"op", "serverInfo"},           {"name", name},
              {"capabilities", capabilities}, {"supportedEncodings", json::array()},
              {"metadata", json::object()},   {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<AdvertisedChannel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(int level, std::string_view message) {
  // Messages quote what the client sent; dump() with replacement keeps invalid UTF-8 from
  // throwing.
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::vector<std::uint8_t> message_data(std::uint32_t subscription, std::uint64_t timestamp,
                                       const std::uint8_t* payload, std::size_t size) {
  std::vector<std::uint8_t> out;
  out.reserve(13 + size);
  out.push_back(0x01);
  put_le(out, subscription, 4);
  put_le(out, timestamp, 8);
  if (size) out.insert(out.end(), payload, payload + size);
  return out;
}

std::vector<std::uint8_t> time_message(std::uint64_t timestamp) {
  std::vector<std::uint8_t> out{0x02};
  put_le(out, timestamp, 8);
  return out;
}

}  // namespace dfg::view::ws
