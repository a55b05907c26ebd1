#pragma once
// What `dfg topic list|echo|hz` does: join a domain as an observer (a participant with no
// writers) and look at the topics of a running graph through the DDS builtin topics.
#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include "dfg/dds/settings.hpp"

namespace dfg::dds {

struct TopicInfo {
  std::string name;
  std::string type;                       ///< DDS type name
  std::string dfg_type;                   ///< the dfg type when a codec knows it, else ""
  int publishers = 0, subscribers = 0;    ///< alive writers and readers, other than this observer's
  std::vector<std::string> writers_from;  ///< participant names of the writers ("dfg:demo:drone")
  std::vector<std::string> readers_from;
};

/// The topics discovered within `wait` (sorted by name).
std::vector<TopicInfo> list_topics(const HostSettings& s, double wait_seconds);

struct WatchOptions {
  int count = 0;                      ///< echo: stop after this many samples (0: never)
  double duration = 0;                ///< s, stop after this long (0: never)
  double window = 1.0;                ///< hz: seconds per report
  double discovery = 5.0;             ///< s, how long to wait for a writer of the topic to appear
  std::atomic<bool>* stop = nullptr;  ///< set from a signal handler to stop
};

/// Prints one line per sample of `topic` to `out`. Returns 0, or 1 when the topic was not found
/// or its type is unknown.
int echo_topic(const HostSettings& s, const std::string& topic, const WatchOptions& o,
               std::FILE* out);
/// Prints the rate of `topic` every window (like `ros2 topic hz`). Same return values.
int hz_topic(const HostSettings& s, const std::string& topic, const WatchOptions& o,
             std::FILE* out);

}  // namespace dfg::dds
