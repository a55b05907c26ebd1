#pragma once
// The hop of the DDS transport: a Publisher encodes dfg messages and writes them on a topic; a
// Subscriber takes samples, decodes them and hands the messages to a callback. HostLink builds
// the graph's cross-host edges from these; the benchmark measures them against bare C.
#include <dds/dds.h>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/participant.hpp"

namespace spdlog {
class logger;
}

namespace dfg::dds {

/// Named counters of a transport (drops by reason, deadline misses, ...), thread-safe. Every
/// count is also logged (the first few of each name, then every 100th).
class Stats {
 public:
  explicit Stats(std::shared_ptr<spdlog::logger> log = {});
  void count(const std::string& name, const std::string& detail = "", std::int64_t n = 1);
  std::map<std::string, std::int64_t> snapshot() const;
  std::int64_t get(const std::string& name) const;
  spdlog::logger* log() const { return log_.get(); }

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::int64_t> counters_;
  std::shared_ptr<spdlog::logger> log_;
};

struct TopicQos {
  bool reliable = true;
  int depth = 16;                 ///< KEEP_LAST depth
  bool keep_all = false;          ///< KEEP_ALL (edges with policy: block)
  std::optional<Nanos> deadline;  ///< expected maximum gap between samples
  Nanos max_blocking = from_millis(50);
};

class Publisher {
 public:
  Publisher(Participant& p, const std::string& topic, const Codec& codec, const TopicQos& qos,
            Stats* stats = nullptr);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Encodes and writes. False (counted "dds_write_failed/<topic>") when the write fails.
  bool publish(const Message& m);
  /// Matched remote readers now.
  int matched() const { return matched_.load(); }
  /// Blocks until every matched reader acknowledged everything written, or `timeout`.
  bool wait_for_acks(Nanos timeout);
  const std::string& topic() const { return topic_; }
  const Codec& codec() const { return *codec_; }
  dds_entity_t handle() const { return writer_; }

 private:
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t, void*);
  static void on_deadline(dds_entity_t, const dds_offered_deadline_missed_status_t, void*);
  std::string topic_;
  const Codec* codec_;
  Stats* stats_;
  dds_entity_t writer_ = 0;
  std::atomic<int> matched_{0};
};

class Subscriber {
 public:
  using Callback = std::function<void(MessagePtr)>;
  /// Samples are delivered to `cb` on Cyclone's receive thread (keep it short). A paused
  /// subscriber leaves samples in the reader until resume().
  Subscriber(Participant& p, const std::string& topic, const Codec& codec, const TopicQos& qos,
             Callback cb, Stats* stats = nullptr, bool paused = false);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  void resume();
  void pause();
  /// Matched remote writers now, and ever.
  int matched() const { return matched_.load(); }
  std::int64_t ever_matched() const { return ever_matched_.load(); }
  std::int64_t received() const { return received_.load(); }
  /// Valid samples taken and handled (delivered or dropped as undecodable): what the step
  /// clock compares with the writer's count. Counted after the callback returned.
  std::int64_t taken() const { return taken_.load(); }
  const std::string& topic() const { return topic_; }
  const Codec& codec() const { return *codec_; }
  dds_entity_t handle() const { return reader_; }
  /// Takes and delivers what is waiting (also called by the listener).
  void drain();

 private:
  void drain_reader(dds_entity_t reader);
  static void on_data(dds_entity_t, void*);
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t, void*);
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t, void*);
  static void on_lost(dds_entity_t, const dds_sample_lost_status_t, void*);
  std::string topic_;
  const Codec* codec_;
  Callback cb_;
  Stats* stats_;
  dds_entity_t reader_ = 0;
  std::mutex take_mu_;          // one taker at a time keeps the order
  std::uint64_t last_seq_ = 0;  // guarded by take_mu_
  std::atomic<bool> paused_;
  std::atomic<int> matched_{0};
  std::atomic<std::int64_t> ever_matched_{0}, received_{0}, taken_{0};
};

/// What to tell a user when Cyclone refuses an entity with `rc` ("" unless security refused it).
std::string security_hint(dds_return_t rc);

/// The QoS objects (callers delete them with dds_delete_qos).
dds_qos_t* make_qos(const TopicQos& q);

}  // namespace dfg::dds
