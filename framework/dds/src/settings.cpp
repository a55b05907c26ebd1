#include "dfg/dds/settings.hpp"

#include <cstdlib>
#include <stdexcept>

namespace dfg::dds {

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

bool is_address(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == ':')) return false;
  return true;
}

/// A size: a number of bytes, or a string with a Cyclone unit ("64kB", "8MB", "65500B").
std::string size_of(const Value& v) {
  if (v.kind() == Value::Kind::kInt) return std::to_string(v.as_int()) + "B";
  return v.as_string();
}

}  // namespace

HostSettings parse_host_settings(const std::string& host, const Value& value) {
  HostSettings s;
  s.host = host;
  if (!value.is_null()) {
    if (value.kind() != Value::Kind::kMap)
      throw std::invalid_argument("hosts." + host + ": expected a map of settings");
    for (const auto& [key, v] : value.as_map()) {
      try {
        if (key == "domain")
          s.domain = static_cast<int>(v.as_int());
        else if (key == "interface")
          s.interface = v.as_string();
        else if (key == "peers")
          s.peers = v.as<std::vector<std::string>>();
        else if (key == "multicast")
          s.multicast = v.as_bool();
        else if (key == "ros2_compatible")
          s.ros2_compatible = v.as_bool();
        else if (key == "max_message_size")
          s.max_message_size = size_of(v);
        else if (key == "fragment_size")
          s.fragment_size = size_of(v);
        else if (key == "whc_high")
          s.whc_high = size_of(v);
        else if (key == "socket_receive_buffer")
          s.socket_receive_buffer = size_of(v);
        else if (key == "socket_send_buffer")
          s.socket_send_buffer = size_of(v);
        else if (key == "lease_duration")
          s.lease_duration = v.as_double();
        else if (key == "participant_index")
          s.participant_index =
              v.kind() == Value::Kind::kInt ? std::to_string(v.as_int()) : v.as_string();
        else if (key == "max_participant_index")
          s.max_participant_index = static_cast<int>(v.as_int());
        else if (key == "max_blocking_time")
          s.max_blocking_time = v.as_double();
        else if (key == "ack_timeout")
          s.ack_timeout = v.as_double();
        else if (key == "wait_for_peers")
          s.wait_for_peers = v.as_double();
        else if (key == "config")
          s.config = v.as_string();
        else if (key == "config_file")
          s.config_file = v.as_string();
        else
          throw std::invalid_argument(
              "unknown setting (known: domain, interface, peers, multicast, ros2_compatible, "
              "max_message_size, fragment_size, whc_high, socket_receive_buffer, "
              "socket_send_buffer, lease_duration, participant_index, max_participant_index, "
              "max_blocking_time, ack_timeout, wait_for_peers, config, config_file)");
      } catch (const ValueError& e) {
        throw std::invalid_argument("hosts." + host + "." + key + ": " + e.what());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("hosts." + host + "." + key + ": " + e.what());
      }
    }
  }
  if (const char* d = std::getenv("DFG_DDS_DOMAIN"); d && *d) s.domain = std::atoi(d);
  if (s.domain < 0 || s.domain > 230)
    throw std::invalid_argument("hosts." + host + ".domain: " + std::to_string(s.domain) +
                                " is outside 0..230");
  if (s.lease_duration <= 0 || s.max_blocking_time < 0 || s.ack_timeout < 0 || s.wait_for_peers < 0)
    throw std::invalid_argument("hosts." + host + ": durations must be positive");
  return s;
}

std::string cyclone_config(const HostSettings& s) {
  if (!s.config_file.empty()) return "file://" + s.config_file;
  std::string x = "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General>";
  if (!s.interface.empty())
    x += "<Interfaces><NetworkInterface " +
         std::string(is_address(s.interface) ? "address" : "name") + "=\"" +
         xml_escape(s.interface) + "\"/></Interfaces>";
  x += std::string("<AllowMulticast>") + (s.multicast ? "default" : "false") + "</AllowMulticast>";
  x += "<MaxMessageSize>" + xml_escape(s.max_message_size) + "</MaxMessageSize>";
  x += "<FragmentSize>" + xml_escape(s.fragment_size) + "</FragmentSize>";
  x += "</General><Discovery>";
  x += "<ParticipantIndex>" + xml_escape(s.participant_index) + "</ParticipantIndex>";
  x += "<MaxAutoParticipantIndex>" + std::to_string(s.max_participant_index) +
       "</MaxAutoParticipantIndex>";
  if (!s.peers.empty()) {
    x += "<Peers>";
    for (const auto& p : s.peers) x += "<Peer Address=\"" + xml_escape(p) + "\"/>";
    x += "</Peers>";
  }
  x += "<LeaseDuration>" + std::to_string(static_cast<long long>(s.lease_duration * 1000 + 0.5)) +
       "ms</LeaseDuration>";
  x += "</Discovery><Internal>";
  x += "<Watermarks><WhcHigh>" + xml_escape(s.whc_high) + "</WhcHigh></Watermarks>";
  x += "<SocketReceiveBufferSize max=\"" + xml_escape(s.socket_receive_buffer) + "\"/>";
  x += "<SocketSendBufferSize max=\"" + xml_escape(s.socket_send_buffer) + "\"/>";
  x += "</Internal>" + s.config + "</Domain></CycloneDDS>";
  return x;
}

}  // namespace dfg::dds
