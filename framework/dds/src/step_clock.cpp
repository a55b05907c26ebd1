#include "step_clock.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg_clock.h"

namespace dfg::dds {

namespace {
// A host silent this long is taken as lost: the run stops with an error instead of hanging.
// Long enough for the slowest instant of a node here (BPA on a large cloud: ~1 s).
constexpr auto kSilence = std::chrono::seconds(60);
}  // namespace

DdsStepClock::DdsStepClock(Participant& p, std::string graph, std::string host,
                           std::vector<std::string> hosts,
                           std::vector<std::pair<std::string, std::string>> topics,
                           std::shared_ptr<spdlog::logger> log)
    : graph_(std::move(graph)),
      host_(std::move(host)),
      topics_(std::move(topics)),
      log_(std::move(log)),
      sent_(topics_.size()) {
  for (auto& h : hosts)
    if (h != host_) peers_.push_back(h);
  TopicQos q;
  q.reliable = true;
  q.keep_all = true;
  q.max_blocking = from_seconds(10);
  dds_qos_t* qos = make_qos(q);
  topic_ = p.topic("dfg/__step_clock", &dfg_dds_StepStatus_desc);
  writer_ = check(dds_create_writer(p.publisher(), topic_, qos, nullptr),
                  "step clock writer");  // in the host's partition
  reader_ = check(dds_create_reader(p.subscriber(), topic_, qos, nullptr), "step clock reader");
  dds_delete_qos(qos);
  waitset_ = check(dds_create_waitset(DDS_CYCLONEDDS_HANDLE), "step clock waitset");
  readcond_ = check(dds_create_readcondition(reader_, DDS_ANY_STATE), "step clock read condition");
  guard_ = check(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE), "step clock guard");
  check(dds_waitset_attach(waitset_, readcond_, 0), "step clock attach");
  check(dds_waitset_attach(waitset_, guard_, 1), "step clock attach");
}

DdsStepClock::~DdsStepClock() {
  // Calls still waiting (the run ended between them) get an answer instead of hanging.
  {
    std::lock_guard<std::mutex> lock(tasks_mu_);
    for (auto& t : tasks_) {
      t->result.status = CallStatus::kUnavailable;
      t->result.error = "the serving host's run ended";
      t->done = true;
    }
    tasks_.clear();
  }
  tasks_cv_.notify_all();
  dds_delete(waitset_);
  dds_delete(guard_);
  dds_delete(reader_);
  dds_delete(writer_);
}

int DdsStepClock::topic_index(const std::string& topic) const {
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].first == topic) return static_cast<int>(i);
  return -1;
}

void DdsStepClock::attach(Executor& ex, std::map<int, const Subscriber*> readers) {
  ex_ = &ex;
  readers_ = std::move(readers);
}

void DdsStepClock::count_sent(int topic) { sent_[static_cast<std::size_t>(topic)].fetch_add(1); }

void DdsStepClock::receive(std::vector<std::pair<std::string, std::string>> targets, MessagePtr m) {
  std::lock_guard<std::mutex> lock(inbox_mu_);
  inbox_.emplace_back(std::move(targets), std::move(m));
}

CallResult<Message> DdsStepClock::serve(std::function<CallResult<Message>()> task) {
  if (left_.load()) {
    CallResult<Message> r;
    r.error = "the serving host left the run";
    return r;
  }
  auto t = std::make_shared<Task>();
  t->fn = std::move(task);
  {
    std::lock_guard<std::mutex> lock(tasks_mu_);
    tasks_.push_back(t);
  }
  dds_set_guardcondition(guard_, true);
  std::unique_lock<std::mutex> lock(tasks_mu_);
  tasks_cv_.wait(lock, [&] { return t->done; });
  return t->result;
}

bool DdsStepClock::wait_for_peers(const std::atomic<bool>& interrupted) {
  auto last_note = std::chrono::steady_clock::now();
  for (;;) {
    dds_publication_matched_status_t pm{};
    dds_subscription_matched_status_t sm{};
    dds_get_publication_matched_status(writer_, &pm);
    dds_get_subscription_matched_status(reader_, &sm);
    // our own reader and writer match each other too
    if (pm.current_count >= peers_.size() + 1 && sm.current_count >= peers_.size() + 1) return true;
    if (interrupted.load()) return false;
    if (std::chrono::steady_clock::now() - last_note > std::chrono::seconds(5)) {
      last_note = std::chrono::steady_clock::now();
      log_->info(
          "step clock: waiting for the other hosts ({} of {} there); each must run with the "
          "deterministic clock",
          std::min<std::size_t>(sm.current_count, peers_.size() + 1) - 1, peers_.size());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void DdsStepClock::publish(int phase, Nanos time, bool finished, bool leaving) {
  dfg_dds_StepStatus s{};
  s.graph = const_cast<char*>(graph_.c_str());
  s.host = const_cast<char*>(host_.c_str());
  s.round = round_;
  s.phase = static_cast<std::uint8_t>(phase);
  s.time = time;
  s.finished = finished;
  s.leaving = leaving;
  std::vector<std::uint64_t> sent(sent_.size());
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = sent_[i].load();
  s.sent._length = s.sent._maximum = static_cast<std::uint32_t>(sent.size());
  s.sent._buffer = sent.data();
  s.sent._release = false;
  check(dds_write(writer_, &s), "step clock write");
}

void DdsStepClock::take_statuses() {
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  for (;;) {
    std::fill(std::begin(samples), std::end(samples), nullptr);
    const int n = dds_take(reader_, samples, infos, 16, 16);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* s = static_cast<const dfg_dds_StepStatus*>(samples[i]);
      if (!s->graph || !s->host || graph_ != s->graph || host_ == s->host) continue;
      Status st;
      st.round = s->round;
      st.phase = s->phase;
      st.time = s->time;
      st.finished = s->finished;
      st.leaving = s->leaving;
      st.sent.assign(s->sent._buffer, s->sent._buffer + s->sent._length);
      if (st.leaving) gone_[s->host] = true;
      statuses_[s->host][{st.round, st.phase}] = std::move(st);
    }
    dds_return_loan(reader_, samples, n);
    if (n < 16) return;
  }
}

const DdsStepClock::Status* DdsStepClock::status_of(const std::string& host, int phase) const {
  auto h = statuses_.find(host);
  if (h == statuses_.end()) return nullptr;
  auto s = h->second.find({round_, phase});
  return s == h->second.end() ? nullptr : &s->second;
}

void DdsStepClock::wait(const std::function<bool()>& ready, const char* what) {
  auto since = std::chrono::steady_clock::now();
  for (;;) {
    take_statuses();
    // Serve the calls of other hosts (this host is between two instants).
    for (;;) {
      std::shared_ptr<Task> t;
      {
        std::lock_guard<std::mutex> lock(tasks_mu_);
        if (tasks_.empty()) break;
        t = tasks_.front();
        tasks_.pop_front();
      }
      CallResult<Message> r = t->fn();
      {
        std::lock_guard<std::mutex> lock(tasks_mu_);
        t->result = std::move(r);
        t->done = true;
      }
      tasks_cv_.notify_all();
      since = std::chrono::steady_clock::now();
    }
    if (ready()) return;
    if (std::chrono::steady_clock::now() - since > kSilence)
      throw std::runtime_error(
          std::string("no word from the other hosts for 60 s while waiting for ") + what +
          " (round " + std::to_string(round_) + ")");
    dds_attach_t hit[2];
    dds_waitset_wait(waitset_, hit, 2, DDS_MSECS(20));
    bool fired = false;
    dds_take_guardcondition(guard_, &fired);
  }
}

Nanos DdsStepClock::next_step(Nanos done, Nanos next_local, bool finished) {
  if (left_) return kNoEvent;
  ++round_;
  // 1. the instant is done: counts out, everyone's counts and messages in
  publish(1, done, finished, false);
  wait(
      [&] {
        for (const auto& h : peers_) {
          if (gone_.count(h)) continue;
          const Status* s = status_of(h, 1);
          if (!s) return false;
          for (std::size_t i = 0; i < topics_.size() && i < s->sent.size(); ++i) {
            if (topics_[i].second != h) continue;
            auto r = readers_.find(static_cast<int>(i));
            if (r != readers_.end() && static_cast<std::uint64_t>(r->second->taken()) < s->sent[i])
              return false;
          }
        }
        return true;
      },
      "the other hosts' messages");
  std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, MessagePtr>> arrived;
  {
    std::lock_guard<std::mutex> lock(inbox_mu_);
    arrived.swap(inbox_);
  }
  for (auto& [targets, m] : arrived)
    for (const auto& [node, input] : targets) ex_->inject(node, input, m);
  // 2. the next instant: the earliest of all
  const Nanos mine = arrived.empty() ? next_local : done;
  const bool fin = finished && arrived.empty();
  publish(2, mine, fin, false);
  wait(
      [&] {
        for (const auto& h : peers_)
          if (!gone_.count(h) && !status_of(h, 2)) return false;
        return true;
      },
      "the other hosts' next instants");
  Nanos next = mine;
  bool all_finished = fin;
  for (const auto& h : peers_) {
    if (gone_.count(h)) continue;
    const Status* s = status_of(h, 2);
    next = std::min(next, s->time);
    all_finished = all_finished && s->finished;
  }
  // older rounds are no longer needed
  for (auto& [h, m] : statuses_)
    while (!m.empty() && m.begin()->first.first + 1 < round_) m.erase(m.begin());
  if (all_finished) return kNoEvent;
  return next;
}

void DdsStepClock::leave() {
  if (left_.exchange(true)) return;
  ++round_;
  try {
    publish(1, 0, true, true);
  } catch (const std::exception& e) {
    log_->warn("step clock: could not tell the other hosts that this one leaves: {}", e.what());
  }
  // Calls waiting for this host are answered: it no longer serves.
  std::lock_guard<std::mutex> lock(tasks_mu_);
  for (auto& t : tasks_) {
    t->result.status = CallStatus::kUnavailable;
    t->result.error = "the serving host left the run";
    t->done = true;
  }
  tasks_.clear();
  tasks_cv_.notify_all();
}

}  // namespace dfg::dds
