#pragma once
// The DDS settings of one host, from the graph file's `hosts:` map:
//
//   hosts:
//     drone:  {domain: 7, interface: wlan0, peers: [192.168.1.20, 192.168.1.10]}
//     ground: {domain: 7, interface: wlan0, peers: [192.168.1.10, 192.168.1.20], ros2_compatible:
//     true}
//
// Every key is optional; the defaults run every host on this machine over loopback without
// multicast (docs/platform.md trap 5). The Cyclone DDS XML configuration is generated from them and
// passed to dds_create_domain (CYCLONEDDS_URI is not used).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dfg/time.hpp"
#include "dfg/value.hpp"

namespace dfg::dds {

/// DDS Security (authentication, access control, encryption) of one host: the files made by
/// tools/dds_security/make_security.sh. Paths are absolute once parsed (a graph file's relative
/// paths are resolved against its folder). Security is on when `enabled()`.
struct SecuritySettings {
  std::string identity_ca;           ///< PEM: the CA that signed every host's identity
  std::string identity_certificate;  ///< PEM: this host's identity, signed by identity_ca
  std::string private_key;           ///< PEM: this host's private key
  std::string permissions_ca;        ///< PEM: the CA that signed governance and permissions
  std::string governance;            ///< S/MIME-signed governance document (.p7s)
  std::string permissions;           ///< S/MIME-signed permissions document (.p7s)
  std::string plugins;  ///< folder of libdds_security_{auth,ac,crypto}.so ("": next to libddsc)
  bool enabled() const { return !identity_certificate.empty(); }
};

struct HostSettings {
  std::string host;  ///< the host's name in the graph
  int domain = 0;    ///< DDS domain id (0..230); env DFG_DDS_DOMAIN overrides
  /// DDS partitions of every reader and writer of the host (empty: the default partition).
  /// Two graphs on one domain with different partitions never see each other's messages.
  std::vector<std::string> partitions;
  SecuritySettings security;
  std::string interface = "lo";  ///< network interface name or address ("" : Cyclone chooses)
  std::vector<std::string> peers{"127.0.0.1"};  ///< unicast discovery addresses (host[:port])
  bool multicast = false;                   ///< AllowMulticast (false: unicast discovery via peers)
  bool ros2_compatible = false;             ///< also publish ROS 2 typed "rt/" mirrors (see README)
  std::string max_message_size = "65500B";  ///< General/MaxMessageSize
  std::string fragment_size = "65000B";     ///< General/FragmentSize
  std::string whc_high = "8MB";             ///< Internal/Watermarks/WhcHigh
  std::string socket_receive_buffer = "4MB";  ///< Internal/SocketReceiveBufferSize@max
  std::string socket_send_buffer = "4MB";     ///< Internal/SocketSendBufferSize@max
  double lease_duration = 5.0;  ///< s, Discovery/LeaseDuration: a killed peer is gone after this
  std::string participant_index = "auto";  ///< Discovery/ParticipantIndex
  int max_participant_index = 32;  ///< Discovery/MaxAutoParticipantIndex (> processes per machine)
  double max_blocking_time =
      0.05;                     ///< s, a reliable writer waits at most this for room, then drops
  double ack_timeout = 2.0;     ///< s, at exit: wait this long for readers to acknowledge
  double wait_for_peers = 3.0;  ///< s, at start: wait this long for the remote readers and
                                ///< servers of this host's writers and clients to appear
  std::string config;           ///< raw XML inside <Domain> appended after the generated one
  std::string config_file;      ///< a whole Cyclone config file instead of the generated one
};

/// Where the settings come from, for resolving paths and naming the place of an error.
struct SettingsSource {
  std::string base_dir;  ///< relative security paths are resolved against this ("": as given)
  /// "file:line:col: " of a setting by its dotted path ("drone.security.governance"), or "".
  std::function<std::string(const std::string&)> where;
};

/// Reads `value` (a host's entry of `hosts:`; null for {}). Throws std::invalid_argument naming
/// the host and the key for unknown keys, values of the wrong kind and missing security files.
HostSettings parse_host_settings(const std::string& host, const Value& value,
                                 const SettingsSource& source = {});

/// The folder holding the DDS Security plugins for `s` (s.plugins, else next to libddsc or in
/// its Debian subfolder libddsc0debian/), or "" when they are not installed.
std::string security_plugins_dir(const SecuritySettings& s);

/// The Cyclone DDS configuration (XML) for `s`.
std::string cyclone_config(const HostSettings& s);

}  // namespace dfg::dds
