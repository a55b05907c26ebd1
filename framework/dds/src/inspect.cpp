#include "dfg/dds/inspect.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"

namespace dfg::dds {

namespace {

using Clock = std::chrono::steady_clock;

std::string guid_text(const dds_guid_t& g) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x%02x:%02x%02x%02x%02x", g.v[0], g.v[1], g.v[2],
                g.v[3], g.v[4], g.v[5], g.v[6], g.v[7]);
  return buf;
}

bool same(const dds_guid_t& a, const dds_guid_t& b) { return std::memcmp(a.v, b.v, 16) == 0; }

struct Snapshot {
  std::map<std::string, std::string> participant_names;  // guid text -> name
  std::map<std::string, TopicInfo> topics;
};

/// Reads what the builtin topics hold now.
Snapshot snapshot(dds_entity_t participant, dds_entity_t preader, dds_entity_t wreader,
                  dds_entity_t rreader) {
  Snapshot s;
  dds_guid_t self;
  dds_get_guid(participant, &self);
  constexpr int kMax = 256;
  void* samples[kMax];
  dds_sample_info_t infos[kMax];
  std::fill(std::begin(samples), std::end(samples), nullptr);
  int n = dds_read(preader, samples, infos, kMax, kMax);
  for (int i = 0; i < n; ++i) {
    if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    char* name = nullptr;
    std::string label;
    if (p->qos && dds_qget_entity_name(p->qos, &name) && name) label = name;
    dds_free(name);
    char* hostname = nullptr;
    if (p->qos && dds_qget_prop(p->qos, "__Hostname", &hostname) && hostname)
      label += (label.empty() ? "" : "@") + std::string(hostname);
    dds_free(hostname);
    s.participant_names[guid_text(p->key)] = label.empty() ? guid_text(p->key) : label;
  }
  if (n > 0) dds_return_loan(preader, samples, n);
  for (int pass = 0; pass < 2; ++pass) {
    dds_entity_t rd = pass == 0 ? wreader : rreader;
    std::fill(std::begin(samples), std::end(samples), nullptr);
    n = dds_read(rd, samples, infos, kMax, kMax);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (same(e->participant_key, self)) continue;
      std::string topic = e->topic_name ? e->topic_name : "";
      if (topic.rfind("DCPS", 0) == 0 || topic.empty()) continue;
      TopicInfo& t = s.topics[topic];
      t.name = topic;
      t.type = e->type_name ? e->type_name : "";
      const Codec* c = find_codec_by_wire_type(t.type);
      t.dfg_type = c ? std::string(c->type_name()) + (c->ros2() ? " (ROS 2)" : "") : "";
      std::string who = guid_text(e->participant_key);
      auto it = s.participant_names.find(who);
      if (it != s.participant_names.end()) who = it->second;
      if (pass == 0) {
        ++t.publishers;
        if (std::find(t.writers_from.begin(), t.writers_from.end(), who) == t.writers_from.end())
          t.writers_from.push_back(who);
      } else {
        ++t.subscribers;
        if (std::find(t.readers_from.begin(), t.readers_from.end(), who) == t.readers_from.end())
          t.readers_from.push_back(who);
      }
    }
    if (n > 0) dds_return_loan(rd, samples, n);
  }
  return s;
}

struct Observer {
  Participant participant;
  dds_entity_t preader, wreader, rreader;
  explicit Observer(const HostSettings& s)
      : participant(s, "dfg:topic-observer"),
        preader(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr,
                                  nullptr)),
        wreader(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr,
                                  nullptr)),
        rreader(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr,
                                  nullptr)) {
    check(preader, "builtin participant reader");
    check(wreader, "builtin publication reader");
    check(rreader, "builtin subscription reader");
  }
  Snapshot now() { return snapshot(participant.handle(), preader, wreader, rreader); }
};

bool stopped(const WatchOptions& o, Clock::time_point t0) {
  if (o.stop && o.stop->load()) return true;
  return o.duration > 0 && std::chrono::duration<double>(Clock::now() - t0).count() >= o.duration;
}

/// Waits for a writer of `topic` and returns its codec (nullptr: not found / unknown type).
const Codec* find_topic_codec(Observer& obs, const std::string& topic, const WatchOptions& o,
                              std::FILE* out) {
  auto t0 = Clock::now();
  for (;;) {
    Snapshot s = obs.now();
    auto it = s.topics.find(topic);
    if (it != s.topics.end() && it->second.publishers > 0) {
      const Codec* c = find_codec_by_wire_type(it->second.type);
      if (!c)
        std::fprintf(out, "topic '%s' has type %s, which no dfg codec knows\n", topic.c_str(),
                     it->second.type.c_str());
      return c;
    }
    if (std::chrono::duration<double>(Clock::now() - t0).count() >= o.discovery ||
        (o.stop && o.stop->load())) {
      std::fprintf(out,
                   "no writer of topic '%s' found within %.1f s (see `dfg topic list`); only the "
                   "edges that cross hosts and the outputs exposed with `dfg run --expose "
                   "node/port` or the graph's `expose:` are on DDS\n",
                   topic.c_str(), o.discovery);
      return nullptr;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

TopicQos observer_qos() {
  TopicQos q;
  q.reliable = false;  // matches reliable and best-effort writers alike
  q.depth = 100;
  return q;
}

}  // namespace

std::vector<TopicInfo> list_topics(const HostSettings& s, double wait_seconds) {
  Observer obs(s);
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_seconds));
  std::vector<TopicInfo> out;
  for (auto& [_, t] : obs.now().topics) out.push_back(t);
  return out;
}

int echo_topic(const HostSettings& s, const std::string& topic, const WatchOptions& o,
               std::FILE* out) {
  Observer obs(s);
  const Codec* codec = find_topic_codec(obs, topic, o, out);
  if (!codec) return 1;
  std::mutex mu;
  std::atomic<int> seen{0};
  Stats stats;
  Subscriber sub(
      obs.participant, topic, *codec, observer_qos(),
      [&](MessagePtr m) {
        std::lock_guard<std::mutex> lock(mu);
        if (o.count > 0 && seen.load() >= o.count) return;
        std::fprintf(out, "%s\n", codec->describe(*m).c_str());
        std::fflush(out);
        ++seen;
      },
      &stats);
  auto t0 = Clock::now();
  while (!stopped(o, t0) && !(o.count > 0 && seen.load() >= o.count))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (const auto& [k, v] : stats.snapshot())
    std::fprintf(out, "%s: %lld\n", k.c_str(), static_cast<long long>(v));
  return 0;
}

int hz_topic(const HostSettings& s, const std::string& topic, const WatchOptions& o,
             std::FILE* out) {
  Observer obs(s);
  const Codec* codec = find_topic_codec(obs, topic, o, out);
  if (!codec) return 1;
  std::mutex mu;
  std::vector<double> arrivals;  // s since t0
  auto t0 = Clock::now();
  Stats stats;
  Subscriber sub(
      obs.participant, topic, *codec, observer_qos(),
      [&](MessagePtr) {
        std::lock_guard<std::mutex> lock(mu);
        arrivals.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      },
      &stats);
  double next = o.window;
  std::int64_t total = 0;
  while (!stopped(o, t0)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    double now = std::chrono::duration<double>(Clock::now() - t0).count();
    if (now < next) continue;
    next = now + o.window;
    std::vector<double> a;
    {
      std::lock_guard<std::mutex> lock(mu);
      a.swap(arrivals);
    }
    total += static_cast<std::int64_t>(a.size());
    if (a.size() < 2) {
      std::fprintf(out, "%s: %zu samples in the last %.1f s\n", topic.c_str(), a.size(), o.window);
    } else {
      std::vector<double> gaps;
      for (std::size_t i = 1; i < a.size(); ++i) gaps.push_back(a[i] - a[i - 1]);
      double mean = (a.back() - a.front()) / static_cast<double>(gaps.size());
      double var = 0;
      for (double g : gaps) var += (g - mean) * (g - mean);
      auto [mn, mx] = std::minmax_element(gaps.begin(), gaps.end());
      std::fprintf(out,
                   "%s: average rate %.3f Hz  min %.4f s max %.4f s std dev %.5f s  window %zu\n",
                   topic.c_str(), 1.0 / mean, *mn, *mx,
                   std::sqrt(var / static_cast<double>(gaps.size())), a.size());
    }
    std::fflush(out);
  }
  std::fprintf(out, "%lld samples\n", static_cast<long long>(total));
  return 0;
}

}  // namespace dfg::dds
