#include "dfg/dds/settings.hpp"

#include <dds/dds.h>
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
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

const char* const kPlugins[] = {"libdds_security_auth.so", "libdds_security_ac.so",
                                "libdds_security_crypto.so"};

bool has_plugins(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const char* p : kPlugins)
    if (!std::filesystem::is_regular_file(dir / p, ec)) return false;
  return true;
}

/// The `security:` map of a host: every file is required, resolved and checked here, so that a
/// wrong path is reported with its place in the graph file rather than as Cyclone's "Error".
SecuritySettings parse_security(const std::string& host, const Value& v,
                                const SettingsSource& source) {
  auto where = [&](const std::string& key) {
    std::string path = host + ".security" + (key.empty() ? "" : "." + key);
    std::string w = source.where ? source.where(path) : std::string();
    return w + "hosts." + path;
  };
  if (v.kind() != Value::Kind::kMap)
    throw std::invalid_argument(where("") + ": expected a map of security files");
  SecuritySettings s;
  struct Field {
    const char* key;
    std::string* out;
    bool file;
  };
  const Field fields[] = {{"identity_ca", &s.identity_ca, true},
                          {"identity_certificate", &s.identity_certificate, true},
                          {"private_key", &s.private_key, true},
                          {"permissions_ca", &s.permissions_ca, true},
                          {"governance", &s.governance, true},
                          {"permissions", &s.permissions, true},
                          {"plugins", &s.plugins, false}};
  const auto& m = v.as_map();
  for (const auto& [key, value] : m) {
    bool known = false;
    for (const auto& f : fields) known = known || key == f.key;
    if (!known)
      throw std::invalid_argument(where(key) +
                                  ": unknown security setting (known: identity_ca, "
                                  "identity_certificate, private_key, permissions_ca, governance, "
                                  "permissions, plugins)");
    if (value.kind() != Value::Kind::kString || value.as_string().empty())
      throw std::invalid_argument(where(key) + ": expected a file path");
  }
  for (const auto& f : fields) {
    auto it = m.find(f.key);
    if (it == m.end()) {
      if (!f.file) continue;
      throw std::invalid_argument(where("") + ": missing '" + f.key +
                                  "' (security needs identity_ca, identity_certificate, "
                                  "private_key, permissions_ca, governance and permissions; "
                                  "tools/dds_security/make_security.sh makes them)");
    }
    std::filesystem::path p(it->second.as_string());
    if (p.is_relative() && !source.base_dir.empty()) p = std::filesystem::path(source.base_dir) / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (f.file ? !std::filesystem::is_regular_file(p, ec) : !std::filesystem::is_directory(p, ec))
      throw std::invalid_argument(where(f.key) + ": no " + (f.file ? "file" : "folder") + " '" +
                                  p.string() + "'" +
                                  (it->second.as_string() != p.string()
                                       ? " ('" + it->second.as_string() + "' in the graph file)"
                                       : std::string()));
    *f.out = std::filesystem::absolute(p, ec).string();
  }
  return s;
}

}  // namespace

std::string security_plugins_dir(const SecuritySettings& s) {
  if (!s.plugins.empty()) return has_plugins(s.plugins) ? s.plugins : std::string();
  // Upstream installs the plugins next to libddsc; Debian in libddsc0debian/ beside it.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) && info.dli_fname) {
    std::filesystem::path lib = std::filesystem::path(info.dli_fname).parent_path();
    for (const auto& d : {lib, lib / "libddsc0debian"})
      if (has_plugins(d)) return d.string();
  }
  return "";
}

HostSettings parse_host_settings(const std::string& host, const Value& value,
                                 const SettingsSource& source) {
  HostSettings s;
  s.host = host;
  auto where = [&](const std::string& key) {
    return source.where ? source.where(key.empty() ? host : host + "." + key) : std::string();
  };
  if (!value.is_null()) {
    if (value.kind() != Value::Kind::kMap)
      throw std::invalid_argument(where("") + "hosts." + host + ": expected a map of settings");
    for (const auto& [key, v] : value.as_map()) {
      if (key == "security") {
        s.security = parse_security(host, v, source);  // names its own place
        continue;
      }
      try {
        if (key == "domain")
          s.domain = static_cast<int>(v.as_int());
        else if (key == "partition") {
          s.partitions = v.kind() == Value::Kind::kList ? v.as<std::vector<std::string>>()
                                                        : std::vector<std::string>{v.as_string()};
          for (const auto& p : s.partitions)
            if (p.empty() || p.find_first_of("*?[]\\") != std::string::npos)
              throw std::invalid_argument("'" + p +
                                          "' is not a partition name (non-empty, no wildcards "
                                          "* ? [ ] or \\)");
        } else if (key == "interface")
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
              "unknown setting (known: domain, partition, security, interface, peers, multicast, "
              "ros2_compatible, "
              "max_message_size, fragment_size, whc_high, socket_receive_buffer, "
              "socket_send_buffer, lease_duration, participant_index, max_participant_index, "
              "max_blocking_time, ack_timeout, wait_for_peers, config, config_file)");
      } catch (const ValueError& e) {
        throw std::invalid_argument(where(key) + "hosts." + host + "." + key + ": " + e.what());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where(key) + "hosts." + host + "." + key + ": " + e.what());
      }
    }
  }
  if (const char* d = std::getenv("DFG_DDS_DOMAIN"); d && *d) s.domain = std::atoi(d);
  if (s.domain < 0 || s.domain > 230)
    throw std::invalid_argument(where("domain") + "hosts." + host +
                                ".domain: " + std::to_string(s.domain) + " is outside 0..230");
  if (s.lease_duration <= 0 || s.max_blocking_time < 0 || s.ack_timeout < 0 || s.wait_for_peers < 0)
    throw std::invalid_argument(where("") + "hosts." + host + ": durations must be positive");
  if (s.security.enabled() && !s.config_file.empty())
    throw std::invalid_argument(where("config_file") + "hosts." + host +
                                ": config_file replaces the generated configuration, security: "
                                "with it; put the <Security> element into that file instead");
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
  x += "</Internal>";
  if (s.security.enabled()) {
    const SecuritySettings& c = s.security;
    std::string dir = security_plugins_dir(c);
    if (dir.empty())
      throw std::invalid_argument(
          "hosts." + s.host +
          ".security: the DDS Security plugins (libdds_security_auth.so, libdds_security_ac.so, "
          "libdds_security_crypto.so) are not installed next to libddsc nor in its "
          "libddsc0debian/ folder; install libddsc0debian or set security.plugins");
    // An absolute path is opened as it is (Cyclone adds "lib" and ".so" to bare names only).
    auto lib = [&](const char* file, const char* init, const char* fini) {
      return "<Library path=\"" + xml_escape(dir + "/" + file) + "\" initFunction=\"" + init +
             "\" finalizeFunction=\"" + fini + "\"/>";
    };
    auto uri = [](const std::string& path) { return "file:" + xml_escape(path); };
    x += "<Security><Authentication>" +
         lib(kPlugins[0], "init_authentication", "finalize_authentication") + "<IdentityCA>" +
         uri(c.identity_ca) + "</IdentityCA><IdentityCertificate>" + uri(c.identity_certificate) +
         "</IdentityCertificate><PrivateKey>" + uri(c.private_key) +
         "</PrivateKey></Authentication><AccessControl>" +
         lib(kPlugins[1], "init_access_control", "finalize_access_control") + "<PermissionsCA>" +
         uri(c.permissions_ca) + "</PermissionsCA><Governance>" + uri(c.governance) +
         "</Governance><Permissions>" + uri(c.permissions) +
         "</Permissions></AccessControl><Cryptographic>" +
         lib(kPlugins[2], "init_crypto", "finalize_crypto") + "</Cryptographic></Security>";
  }
  x += s.config + "</Domain></CycloneDDS>";
  return x;
}

}  // namespace dfg::dds
