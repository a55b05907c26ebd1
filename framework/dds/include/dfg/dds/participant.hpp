#pragma once
// A DDS domain participant of this process, configured from a host's settings. The domain is
// created once per process and domain id (dds_create_domain with the generated config) and
// deleted with its last participant, so nothing is left behind at exit. Readers and writers are
// created under the participant's one publisher and one subscriber, which carry the host's
// partitions.
#include <dds/dds.h>

#include <memory>
#include <string>

#include "dfg/dds/settings.hpp"

namespace dfg::dds {

class Participant {
 public:
  /// `name` is advertised (entity name), e.g. "dfg:demo:drone"; `dfg topic list` shows it.
  Participant(const HostSettings& settings, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  /// The parents of writers and readers (they carry the host's partition QoS).
  dds_entity_t publisher() const { return publisher_; }
  dds_entity_t subscriber() const { return subscriber_; }
  const HostSettings& settings() const { return settings_; }
  /// A topic of this participant (created once per name).
  dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* type);

  struct Domain;  ///< a process-wide domain (participant.cpp)

 private:
  HostSettings settings_;
  std::shared_ptr<Domain> domain_;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0, subscriber_ = 0;
};

/// Throws std::runtime_error with Cyclone's text for a negative return code.
dds_return_t check(dds_return_t rc, const std::string& what);

/// DDS topic names allow letters, digits, '_' and '/': node ids of subgraphs ("a.b") get '_'.
std::string topic_name(const std::string& node, const std::string& port, bool ros2 = false);

}  // namespace dfg::dds
