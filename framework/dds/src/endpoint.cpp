#include "dfg/dds/endpoint.hpp"

#include <spdlog/logger.h>

#include <algorithm>

namespace dfg::dds {

// ---------------------------------------------------------------------------------------------
// Stats

Stats::Stats(std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {}

void Stats::count(const std::string& name, const std::string& detail, std::int64_t n) {
  std::int64_t now;
  {
    std::lock_guard<std::mutex> lock(mu_);
    now = counters_[name] += n;
  }
  if (log_ && (now <= 5 || now % 100 == 0))
    log_->warn("{} (#{}){}{}", name, now, detail.empty() ? "" : ": ", detail);
}

std::map<std::string, std::int64_t> Stats::snapshot() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counters_;
}

std::int64_t Stats::get(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = counters_.find(name);
  return it == counters_.end() ? 0 : it->second;
}

std::string security_hint(dds_return_t rc) {
  return rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
             ? " (this host's grant in the permissions document does not list the topic: make "
               "the permissions for this graph again, tools/dds_security/make_security.sh)"
             : "";
}

// ---------------------------------------------------------------------------------------------
// QoS

dds_qos_t* make_qos(const TopicQos& q) {
  dds_qos_t* qos = dds_create_qos();
  if (q.reliable)
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, q.max_blocking);
  else
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  if (q.keep_all)
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, std::max(1, q.depth));
  if (q.deadline) dds_qset_deadline(qos, *q.deadline);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  return qos;
}

// ---------------------------------------------------------------------------------------------
// Publisher

Publisher::Publisher(Participant& p, const std::string& topic, const Codec& codec,
                     const TopicQos& qos, Stats* stats)
    : topic_(topic), codec_(&codec), stats_(stats) {
  dds_entity_t t = p.topic(topic, codec.descriptor());
  dds_qos_t* q = make_qos(qos);
  dds_listener_t* l = dds_create_listener(this);
  dds_lset_publication_matched(l, &Publisher::on_matched);
  if (qos.deadline) dds_lset_offered_deadline_missed(l, &Publisher::on_deadline);
  writer_ = dds_create_writer(p.publisher(), t, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  if (writer_ < 0)
    throw std::runtime_error("dds: cannot create a writer on '" + topic +
                             "': " + dds_strretcode(writer_) + security_hint(writer_));
}

Publisher::~Publisher() {
  if (writer_ > 0) dds_delete(writer_);
}

bool Publisher::publish(const Message& m) {
  Arena arena;
  void* sample = arena.alloc(codec_->descriptor()->m_size);
  dds_return_t rc;
  try {
    codec_->encode(m, sample, arena);
    rc = dds_write(writer_, sample);
  } catch (const std::exception& e) {
    if (stats_) stats_->count("dds_encode_failed/" + topic_, e.what());
    return false;
  }
  if (rc < 0) {
    if (stats_) stats_->count("dds_write_failed/" + topic_, dds_strretcode(rc));
    return false;
  }
  return true;
}

bool Publisher::wait_for_acks(Nanos timeout) {
  return dds_wait_for_acks(writer_, timeout) == DDS_RETCODE_OK;
}

void Publisher::on_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  static_cast<Publisher*>(arg)->matched_.store(static_cast<int>(s.current_count));
}

void Publisher::on_deadline(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
  auto* self = static_cast<Publisher*>(arg);
  if (self->stats_)
    self->stats_->count("dds_deadline_missed_offered/" + self->topic_,
                        "no sample written within the deadline", s.total_count_change);
}

// ---------------------------------------------------------------------------------------------
// Subscriber

Subscriber::Subscriber(Participant& p, const std::string& topic, const Codec& codec,
                       const TopicQos& qos, Callback cb, Stats* stats, bool paused)
    : topic_(topic), codec_(&codec), cb_(std::move(cb)), stats_(stats), paused_(paused) {
  dds_entity_t t = p.topic(topic, codec.descriptor());
  dds_qos_t* q = make_qos(qos);
  dds_listener_t* l = dds_create_listener(this);
  dds_lset_data_available(l, &Subscriber::on_data);
  dds_lset_subscription_matched(l, &Subscriber::on_matched);
  dds_lset_sample_lost(l, &Subscriber::on_lost);
  if (qos.deadline) dds_lset_requested_deadline_missed(l, &Subscriber::on_deadline);
  reader_ = dds_create_reader(p.subscriber(), t, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  if (reader_ < 0)
    throw std::runtime_error("dds: cannot create a reader on '" + topic +
                             "': " + dds_strretcode(reader_) + security_hint(reader_));
}

Subscriber::~Subscriber() {
  if (reader_ > 0) dds_delete(reader_);  // waits for a listener in progress
}

void Subscriber::resume() {
  paused_.store(false);
  drain();
}

void Subscriber::pause() { paused_.store(true); }

void Subscriber::drain() { drain_reader(reader_); }

void Subscriber::drain_reader(dds_entity_t reader) {
  if (reader <= 0) return;
  std::lock_guard<std::mutex> lock(take_mu_);
  constexpr int kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  while (!paused_.load()) {
    std::fill(std::begin(samples), std::end(samples), nullptr);
    int n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      struct Taken {
        std::atomic<std::int64_t>& n;
        ~Taken() { ++n; }
      } taken{taken_};
      MessagePtr m;
      try {
        m = codec_->decode(samples[i]);
      } catch (const DecodeError& e) {
        if (stats_) stats_->count("dds_dropped_" + e.reason() + "/" + topic_, e.what());
        continue;
      } catch (const std::exception& e) {
        if (stats_) stats_->count("dds_dropped_error/" + topic_, e.what());
        continue;
      }
      ++received_;
      // One writer per topic (per producing port) numbers its messages 1, 2, ...: a jump is
      // what the link lost (best effort, or a reliable writer's history overrun during an
      // outage); a step back is a restarted producer.
      if (m->seq > last_seq_ + 1 && last_seq_ > 0)
        if (stats_)
          stats_->count("dds_lost/" + topic_,
                        "messages missing before seq " + std::to_string(m->seq),
                        static_cast<std::int64_t>(m->seq - last_seq_ - 1));
      last_seq_ = m->seq;
      try {
        cb_(std::move(m));
      } catch (const std::exception& e) {
        if (stats_) stats_->count("dds_delivery_failed/" + topic_, e.what());
      }
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
}

void Subscriber::on_data(dds_entity_t reader, void* arg) {
  auto* self = static_cast<Subscriber*>(arg);
  if (!self->paused_.load()) self->drain_reader(reader);  // reader_ may not be assigned yet
}

void Subscriber::on_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
  auto* self = static_cast<Subscriber*>(arg);
  self->matched_.store(static_cast<int>(s.current_count));
  self->ever_matched_.store(static_cast<std::int64_t>(s.total_count));
}

void Subscriber::on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t s,
                             void* arg) {
  auto* self = static_cast<Subscriber*>(arg);
  if (self->stats_)
    self->stats_->count("dds_deadline_missed/" + self->topic_,
                        "no sample arrived within the edge's deadline", s.total_count_change);
}

void Subscriber::on_lost(dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
  auto* self = static_cast<Subscriber*>(arg);
  if (self->stats_)
    self->stats_->count("dds_samples_lost/" + self->topic_, "", s.total_count_change);
}

}  // namespace dfg::dds
