// Hop latency of dfg's DDS transport against a bare Cyclone C writer and reader, side by side
// in one run, on loopback between two processes (this one and an echo child it starts).
//
//   bare: dds_write of the generated C sample; the echo's listener takes it (loan) and writes
//         it back; our listener takes the reply.
//   dfg:  dfg::dds::Publisher::publish(C++ message) (encode + write); the echo's Subscriber
//         decodes it into a C++ message and publishes it back; our Subscriber decodes the reply.
//
//   dfg_secure: the same over a second domain with DDS Security on (the files of
//         tools/dds_security/make_security.sh for a graph whose topics these are: payloads and
//         submessages encrypted, discovery and liveliness encrypted).
//   query plain and secure: a service call (dfg.msg.MapQuery -> dfg.msg.MapQueryResult, the
//         controller's map query) through ServiceClient::call and the echo's ServiceServer.
//
//   bare waitset: the bare path with this side waiting in a waitset (the echo unchanged).
//   ddsperf: Cyclone's own ddsperf, ping and pong in two processes started by this benchmark,
//         on the same configuration (the XML dfg generates for these settings), waitset mode,
//         the same payload sizes: the reference dfg's target is stated against
//         (`dfg_over_ddsperf`: dfg's p50 round trip over ddsperf's, measured just before it).
//         ddsperf prints half round trips; they are doubled (run_ddsperf). In waitset mode
//         each of its sides hands a sample from Cyclone's receive thread to a thread of its
//         own, where dfg's echo answers in the listener, so dfg can be the faster.
//
// One iteration is a round trip; the hop latency is half of it. Payloads: a 64 B message
// (dfg.msg.Trigger, 64 bytes serialized), a 640x360 gray image and a 1 MiB image. Counters:
// p50_us / p90_us of the round trip over all iterations. The secure cases are skipped with the
// reason where openssl or Cyclone's security plugins are missing. DFG_BENCH_SECURITY_DIR=DIR
// uses the files in DIR instead (made by make_security.sh for kSecureGraph, then edited: e.g.
// another governance document), to measure what a choice of protection costs.
// DFG_BENCH_DDS_XML=XML appends XML inside the configuration's <Domain>, as a host's `config:`
// does (e.g. Cyclone's shared memory, with iceoryx's RouDi running: README "Measured").
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/dds/service.hpp"
#include "dfg/executor.hpp"
#include "dfg_control.h"
#include "dfg_image.h"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"

using namespace dfg;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kDomain = 199, kSecureDomain = 198, kDdsperfDomain = 197;

dds::HostSettings settings() {
  dds::HostSettings s = dds::parse_host_settings("bench", Value());
  s.domain = kDomain;
  // e.g. "<SharedMemory><Enable>true</Enable></SharedMemory>" (a host's `config:`), for every
  // case, ddsperf's included
  if (const char* xml = std::getenv("DFG_BENCH_DDS_XML"); xml && *xml) s.config = xml;
  return s;
}

/// The secure domain's settings for host `host` ("main" or "echo") with the files in `keys`.
dds::HostSettings secure_settings(const std::string& keys, const std::string& host) {
  dds::HostSettings s = settings();
  s.host = host;
  s.domain = kSecureDomain;
  s.security.identity_ca = keys + "/identity_ca.pem";
  s.security.identity_certificate = keys + "/" + host + "/identity.pem";
  s.security.private_key = keys + "/" + host + "/identity_key.pem";
  s.security.permissions_ca = keys + "/permissions_ca.pem";
  s.security.governance = keys + "/governance.p7s";
  s.security.permissions = keys + "/permissions.p7s";
  return s;
}

/// The graph whose topics the secure cases use: its hosts' permissions are what the user's
/// script grants, so the cost measured is that of a real deployment's documents.
const char* kSecureGraph =
    "graph: bench_secure\n"
    "hosts: {main: {domain: 198}, echo: {domain: 198}}\n"
    "nodes:\n"
    "  ping: {type: all_types_source, host: main}\n"
    "  pong: {type: all_types_source, host: echo}\n"
    "  echo_in: {type: all_types_sink, host: echo, inputs: {trigger: ping/trigger, image: "
    "ping/image, scalar: ping/scalar}}\n"
    "  main_in: {type: all_types_sink, host: main, inputs: {trigger: pong/trigger, image: "
    "pong/image}}\n"
    "  query: {type: accumulator, host: echo, inputs: {in: ping/scalar}}\n"
    "  client: {type: monitor, host: main, clients: {total: query/total}}\n";

/// Makes the security files with tools/dds_security/make_security.sh; their folder, or "" and
/// the reason in `why`.
std::string make_security_files(std::string& why) {
  // Files of one's own (e.g. another governance document) for the same graph's hosts.
  if (const char* own = std::getenv("DFG_BENCH_SECURITY_DIR"); own && *own) return own;
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    why = "openssl is not installed";
    return "";
  }
  if (dds::security_plugins_dir({}).empty()) {
    why = "Cyclone's DDS Security plugins are not installed";
    return "";
  }
  char tmpl[] = "/tmp/dfg_bench_security_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) {
    why = "no temporary folder";
    return "";
  }
  std::string d = dir;
  std::ofstream(d + "/bench.yaml") << kSecureGraph;
  setenv("DFG_PLUGIN_PATH", DFG_DDS_TEST_PLUGIN_DIR ":" DFG_PLUGIN_BUILD_DIR, 0);
  std::string cmd = std::string(DFG_SOURCE_DIR) + "/tools/dds_security/make_security.sh " + d +
                    "/bench.yaml " + d + "/keys --dfg " + DFG_BIN + " >" + d + "/make.log 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    why = "make_security.sh failed (" + d + "/make.log)";
    return "";
  }
  return d + "/keys";
}

/// Topic names of one link: the plain one uses bench topics, the secure one the graph's.
struct Names {
  std::string ping[3], pong[3];
  std::string server, service;
};
Names plain_names() {
  Names n;
  const char* p[] = {"64B", "image_640x360", "1MiB"};
  for (int k = 0; k < 3; ++k) {
    n.ping[k] = std::string("bench/dfg/ping/") + p[k];
    n.pong[k] = std::string("bench/dfg/pong/") + p[k];
  }
  n.server = "bench_query";
  n.service = "collision_check";
  return n;
}
Names secure_names() {
  Names n;
  const char* p[] = {"trigger", "image", "image"};  // both images on the graph's image topic
  for (int k = 0; k < 3; ++k) {
    n.ping[k] = std::string("dfg/ping/") + p[k];
    n.pong[k] = std::string("dfg/pong/") + p[k];
  }
  n.server = "query";
  n.service = "total";
  return n;
}

struct Payload {
  const char* name;
  const char* dfg_type;
  const dds_topic_descriptor_t* desc;
};
const Payload kPayloads[] = {{"64B", "dfg.msg.Trigger", &dfg_msg_Trigger_desc},
                             {"image_640x360", "dfg.msg.Image", &dfg_msg_Image_desc},
                             {"1MiB", "dfg.msg.Image", &dfg_msg_Image_desc}};

MessagePtr make_message(int k) {
  if (k == 0) {
    auto t = std::make_shared<msg::Trigger>();
    t->reason = std::string(39, 'x');  // 4 encapsulation + 16 header + 4 length + 40 = 64 bytes
    return t;
  }
  auto im = std::make_shared<msg::Image>();
  im->width = k == 1 ? 640 : 1024;
  im->height = k == 1 ? 360 : 1024;
  im->step = im->width;
  im->frame_id = "cam";
  im->data.assign(static_cast<std::size_t>(im->step) * im->height, 0x5a);
  return im;
}

// ---------------------------------------------------------------------------------------------
// The echo process.

/// The echo's dfg side on one participant: every ping topic published back on its pong topic,
/// and a map query server.
struct EchoLink {
  std::unique_ptr<dds::Participant> p;
  std::map<std::string, std::unique_ptr<dds::Publisher>> pubs;
  std::vector<std::unique_ptr<dds::Subscriber>> subs;
  std::unique_ptr<dds::ServiceServer> server;
  EchoLink(const dds::HostSettings& s, const Names& names) {
    p = std::make_unique<dds::Participant>(s, "dfg:bench:echo");
    for (int k = 0; k < 3; ++k) {
      if (pubs.count(names.pong[k])) continue;
      const dds::Codec& c = *dds::find_codec(kPayloads[k].dfg_type);
      auto pub = std::make_unique<dds::Publisher>(*p, names.pong[k], c, dds::TopicQos{});
      dds::Publisher* pp = pub.get();
      pubs[names.pong[k]] = std::move(pub);
      subs.push_back(std::make_unique<dds::Subscriber>(*p, names.ping[k], c, dds::TopicQos{},
                                                       [pp](MessagePtr m) { pp->publish(*m); }));
    }
    server = std::make_unique<dds::ServiceServer>(
        *p, names.server, names.service, *dds::find_codec("dfg.msg.MapQuery"),
        *dds::find_codec("dfg.msg.MapQueryResult"),
        [](MessagePtr request, Nanos) {
          auto r = std::make_shared<msg::MapQueryResult>();
          r->query_stamp = request->stamp;
          r->rays = 50;
          CallResult<Message> out;
          out.status = CallStatus::kOk;
          out.reply = r;
          return out;
        },
        nullptr);
  }
};

int echo_main(const std::string& keys) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  tune_process_allocator();
  dds::Participant p(settings(), "dfg:bench:echo");
  struct Bare {
    dds_entity_t reader, writer;
  };
  std::vector<std::unique_ptr<Bare>> bare;
  dds_qos_t* q = dds::make_qos(dds::TopicQos{});
  for (int k = 0; k < 3; ++k) {
    const Payload& pl = kPayloads[k];
    std::string n = pl.name;
    // bare: write back what was taken, as it is
    auto b = std::make_unique<Bare>();
    b->writer = dds_create_writer(p.handle(), p.topic("bench/bare/pong/" + n, pl.desc), q, nullptr);
    dds_listener_t* l = dds_create_listener(b.get());
    dds_lset_data_available(l, [](dds_entity_t rd, void* arg) {
      auto* self = static_cast<Bare*>(arg);
      void* s[4] = {};
      dds_sample_info_t info[4];
      int got = dds_take(rd, s, info, 4, 4);
      for (int i = 0; i < got; ++i)
        if (info[i].valid_data) dds_write(self->writer, s[i]);
      if (got > 0) dds_return_loan(rd, s, got);
    });
    b->reader = dds_create_reader(p.handle(), p.topic("bench/bare/ping/" + n, pl.desc), q, l);
    dds_delete_listener(l);
    bare.push_back(std::move(b));
  }
  dds_delete_qos(q);
  // dfg: decode into a C++ message, publish it back; on the secure domain too
  auto plain = std::make_unique<EchoLink>(settings(), plain_names());
  std::unique_ptr<EchoLink> secure;
  if (!keys.empty())
    secure = std::make_unique<EchoLink>(secure_settings(keys, "echo"), secure_names());
  char buf[16];
  while (read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }  // until the parent closes the pipe
  secure.reset();
  plain.reset();
  for (auto& b : bare) {
    dds_delete(b->reader);
    dds_delete(b->writer);
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// The measuring side.

struct Waiter {
  std::mutex mu;
  std::condition_variable cv;
  std::uint64_t count = 0;
  void hit() {
    {
      std::lock_guard<std::mutex> lock(mu);
      ++count;
    }
    cv.notify_one();
  }
  bool wait_past(std::uint64_t n) {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(5), [&] { return count > n; });
  }
};

/// The measuring side's dfg endpoints on one participant (plain or secure).
struct Link {
  std::unique_ptr<dds::Participant> p;
  Names names;
  std::map<std::string, std::unique_ptr<dds::Publisher>> pubs;
  std::map<std::string, std::unique_ptr<Waiter>> waits;  // by pong topic
  std::vector<std::unique_ptr<dds::Subscriber>> subs;
  std::unique_ptr<dds::ServiceClient> client;
  Link(const dds::HostSettings& s, Names n) : names(std::move(n)) {
    p = std::make_unique<dds::Participant>(s, "dfg:bench:main");
    for (int k = 0; k < 3; ++k) {
      if (pubs.count(names.ping[k])) continue;
      const dds::Codec& c = *dds::find_codec(kPayloads[k].dfg_type);
      pubs[names.ping[k]] = std::make_unique<dds::Publisher>(*p, names.ping[k], c, dds::TopicQos{});
      Waiter* w = (waits[names.pong[k]] = std::make_unique<Waiter>()).get();
      subs.push_back(std::make_unique<dds::Subscriber>(*p, names.pong[k], c, dds::TopicQos{},
                                                       [w](MessagePtr) { w->hit(); }));
    }
    client = std::make_unique<dds::ServiceClient>(
        *p, names.server, names.service, *dds::find_codec("dfg.msg.MapQuery"),
        *dds::find_codec("dfg.msg.MapQueryResult"), nullptr);
  }
  dds::Publisher& pub(int k) { return *pubs.at(names.ping[k]); }
  Waiter& wait(int k) { return *waits.at(names.pong[k]); }
  bool matched() const {
    for (const auto& [_, pb] : pubs)
      if (pb->matched() == 0) return false;
    for (const auto& sb : subs)
      if (sb->matched() == 0) return false;
    return client->servers() > 0;
  }
};

struct Side {
  std::unique_ptr<dds::Participant> p;
  // bare
  dds_entity_t bare_writer[3] = {}, bare_reader[3] = {};
  dds::Arena bare_arena[3];
  void* bare_c[3] = {};
  MessagePtr msg[3];
  Waiter bare_wait[3];
  // dfg, plain and secure
  std::unique_ptr<Link> plain, secure;
  std::string secure_missing;  // why there is no secure link
  std::string keys;            // the security files (removed at the end)
  pid_t echo = -1;
  int echo_stdin = -1;
};

Side* g_side = nullptr;

void on_bare_pong(dds_entity_t rd, void* arg) {
  auto* w = static_cast<Waiter*>(arg);
  void* s[4] = {};
  dds_sample_info_t info[4];
  int got = dds_take(rd, s, info, 4, 4);
  int valid = 0;
  for (int i = 0; i < got; ++i) valid += info[i].valid_data ? 1 : 0;
  if (got > 0) dds_return_loan(rd, s, got);
  for (int i = 0; i < valid; ++i) w->hit();
}

bool setup(const char* self) {
  tune_process_allocator();
  auto* side = new Side;
  std::string keys = make_security_files(side->secure_missing);
  side->keys = keys;
  int in[2];
  if (pipe(in) != 0) return false;
  side->echo = fork();
  if (side->echo == 0) {
    dup2(in[0], STDIN_FILENO);
    close(in[1]);
    execl(self, self, "--echo", keys.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(in[0]);
  side->echo_stdin = in[1];
  side->p = std::make_unique<dds::Participant>(settings(), "dfg:bench:main");
  dds_qos_t* q = dds::make_qos(dds::TopicQos{});
  for (int k = 0; k < 3; ++k) {
    const Payload& pl = kPayloads[k];
    std::string n = pl.name;
    side->msg[k] = make_message(k);
    const dds::Codec& c = *dds::find_codec(pl.dfg_type);
    side->bare_c[k] = side->bare_arena[k].alloc(pl.desc->m_size);
    c.encode(*side->msg[k], side->bare_c[k],
             side->bare_arena[k]);  // the bare sample: the same C struct
    side->bare_writer[k] = dds_create_writer(
        side->p->handle(), side->p->topic("bench/bare/ping/" + n, pl.desc), q, nullptr);
    dds_listener_t* l = dds_create_listener(&side->bare_wait[k]);
    dds_lset_data_available(l, on_bare_pong);
    side->bare_reader[k] =
        dds_create_reader(side->p->handle(), side->p->topic("bench/bare/pong/" + n, pl.desc), q, l);
    dds_delete_listener(l);
  }
  dds_delete_qos(q);
  side->plain = std::make_unique<Link>(settings(), plain_names());
  if (!keys.empty())
    side->secure = std::make_unique<Link>(secure_settings(keys, "main"), secure_names());
  // Wait until both directions of every pair are matched (the secure ones after the handshake).
  auto end = Clock::now() + std::chrono::seconds(30);
  for (;;) {
    bool all = side->plain->matched() && (!side->secure || side->secure->matched());
    for (int k = 0; k < 3; ++k) {
      dds_publication_matched_status_t pm;
      dds_subscription_matched_status_t sm;
      dds_get_publication_matched_status(side->bare_writer[k], &pm);
      dds_get_subscription_matched_status(side->bare_reader[k], &sm);
      all = all && pm.current_count > 0 && sm.current_count > 0;
    }
    if (all) break;
    if (Clock::now() > end) {
      std::fprintf(stderr, "bench_dds: the echo process did not appear\n");
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  g_side = side;
  return true;
}

void teardown() {
  if (!g_side) return;
  close(g_side->echo_stdin);
  int st;
  waitpid(g_side->echo, &st, 0);
  g_side->secure.reset();
  g_side->plain.reset();
  for (int k = 0; k < 3; ++k) {
    dds_delete(g_side->bare_reader[k]);
    dds_delete(g_side->bare_writer[k]);
  }
  g_side->p.reset();
  if (!g_side->keys.empty() && !std::getenv("DFG_BENCH_SECURITY_DIR")) {
    std::string dir = g_side->keys.substr(0, g_side->keys.rfind('/'));
    if (dir.rfind("/tmp/dfg_bench_security_", 0) == 0)
      std::system(("rm -rf '" + dir + "'").c_str());
  }
  delete g_side;
  g_side = nullptr;
}

void report(benchmark::State& state, std::vector<double>& rt) {
  if (rt.empty()) return;
  std::sort(rt.begin(), rt.end());
  state.counters["p50_us"] = rt[rt.size() / 2] * 1e6;
  state.counters["p90_us"] = rt[rt.size() * 9 / 10] * 1e6;
  state.counters["hop_p50_us"] = rt[rt.size() / 2] * 1e6 / 2;
}

void BM_Bare(benchmark::State& state) {
  int k = static_cast<int>(state.range(0));
  Side& s = *g_side;
  std::vector<double> rt;
  for (auto _ : state) {
    std::uint64_t before;
    {
      std::lock_guard<std::mutex> lock(s.bare_wait[k].mu);
      before = s.bare_wait[k].count;
    }
    auto t0 = Clock::now();
    dds_write(s.bare_writer[k], s.bare_c[k]);
    if (!s.bare_wait[k].wait_past(before)) {
      state.SkipWithError("no reply");
      break;
    }
    double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    rt.push_back(dt);
    state.SetIterationTime(dt);
  }
  state.SetLabel(kPayloads[k].name);
  report(state, rt);
}

/// The bare C path with this side waiting in a waitset instead of a listener and a condition
/// variable (the echo still answers from its listener): how much of the gap to ddsperf is this
/// side's wake-up. The listener is off while it runs and restored after.
void BM_BareWaitset(benchmark::State& state) {
  int k = static_cast<int>(state.range(0));
  Side& s = *g_side;
  const dds_entity_t rd = s.bare_reader[k];
  dds_set_listener(rd, nullptr);
  const dds_entity_t ws = dds_create_waitset(DDS_CYCLONEDDS_HANDLE);
  const dds_entity_t cond = dds_create_readcondition(rd, DDS_ANY_STATE);
  dds_waitset_attach(ws, cond, 0);
  std::vector<double> rt;
  for (auto _ : state) {
    auto t0 = Clock::now();
    dds_write(s.bare_writer[k], s.bare_c[k]);
    int valid = 0;
    while (valid == 0) {
      if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(2)) <= 0) break;
      void* smp[4] = {};
      dds_sample_info_t info[4];
      const int got = dds_take(rd, smp, info, 4, 4);
      for (int i = 0; i < got; ++i) valid += info[i].valid_data ? 1 : 0;
      if (got > 0) dds_return_loan(rd, smp, got);
    }
    if (valid == 0) {
      state.SkipWithError("no reply");
      break;
    }
    double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    rt.push_back(dt);
    state.SetIterationTime(dt);
  }
  dds_waitset_detach(ws, cond);
  dds_delete(cond);
  dds_delete(ws);
  dds_listener_t* l = dds_create_listener(&s.bare_wait[k]);
  dds_lset_data_available(l, on_bare_pong);
  dds_set_listener(rd, l);
  dds_delete_listener(l);
  state.SetLabel(std::string(kPayloads[k].name) + " waitset");
  report(state, rt);
}

void run_dfg(benchmark::State& state, Link* link, const char* label) {
  int k = static_cast<int>(state.range(0));
  if (!link) {
    state.SkipWithError(("no secure link: " + g_side->secure_missing).c_str());
    return;
  }
  std::vector<double> rt;
  Waiter& w = link->wait(k);
  dds::Publisher& pub = link->pub(k);
  for (auto _ : state) {
    std::uint64_t before;
    {
      std::lock_guard<std::mutex> lock(w.mu);
      before = w.count;
    }
    auto t0 = Clock::now();
    pub.publish(*g_side->msg[k]);
    if (!w.wait_past(before)) {
      state.SkipWithError("no reply");
      break;
    }
    double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    rt.push_back(dt);
    state.SetIterationTime(dt);
  }
  state.SetLabel(std::string(kPayloads[k].name) + label);
  report(state, rt);
}

// dfg's last p50 round trip per payload (s), for the ratio to ddsperf's in the next case
double g_dfg_p50[3] = {0, 0, 0};

void BM_Dfg(benchmark::State& state) {
  run_dfg(state, g_side->plain.get(), "");
  const int k = static_cast<int>(state.range(0));
  if (state.counters.count("p50_us")) g_dfg_p50[k] = state.counters["p50_us"] / 1e6;
}

/// ddsperf's round trips for `bytes` of payload over `seconds`: the median of its per-second
/// p50 and p90 lines (the first second, with discovery, left out), in us; empty with the reason
/// when it could not run.
///
/// ddsperf's ping prints half of each round trip: it records (now - the ping's source
/// timestamp) / 2 when the pong comes back (process_pong in Cyclone's src/tools/ddsperf/
/// ddsperf.c), its one-way latency. Its figures are doubled here to compare with the round
/// trips measured above. A check that does not rely on reading its source: without a rate,
/// ping sends the next ping when the pong arrives, so a second holds 1 s / (mean round trip)
/// pings: `rtt_from_count_us` (the seconds over the pings counted) must agree with twice its
/// mean (`mean_us`), and does (it is a little longer: the time between pong and next ping).
struct DdsperfRun {
  double p50_us = 0, p90_us = 0, mean_us = 0, rtt_from_count_us = 0;
  long round_trips = 0;
  std::string error;
};
DdsperfRun run_ddsperf(int bytes, int seconds) {
  DdsperfRun r;
  if (std::system("command -v ddsperf >/dev/null 2>&1") != 0) {
    r.error = "ddsperf is not installed (Debian: cyclonedds-tools)";
    return r;
  }
  // The configuration dfg's participants get, on a domain of its own; the XML has no single
  // quotes, so it travels in a single-quoted shell word.
  const std::string env = "CYCLONEDDS_URI='" + dds::cyclone_config(settings()) + "' ";
  const std::string domain = std::to_string(kDdsperfDomain);
  const std::string pong = env + "ddsperf -i " + domain + " -D " + std::to_string(seconds + 4) +
                           " pong waitset >/dev/null 2>&1 &";
  if (std::system(pong.c_str()) != 0) {
    r.error = "could not start ddsperf pong";
    return r;
  }
  const std::string ping = env + "ddsperf -i " + domain + " -D " + std::to_string(seconds + 1) +
                           " ping size " + std::to_string(bytes) + " waitset 2>&1";
  FILE* out = popen(ping.c_str(), "r");
  if (!out) {
    r.error = "could not start ddsperf ping";
    return r;
  }
  std::vector<double> p50, p90, mean;
  char line[1024];
  int lines = 0;
  while (std::fgets(line, sizeof line, out)) {
    // "[pid] 2.000  host:pid size 64 mean 14.2us min 4.7us 50% 12.6us 90% 13.0us ... cnt 34722"
    // (half round trips, above)
    const char* m = std::strstr(line, " mean ");
    const char* a = std::strstr(line, " 50% ");
    const char* b = std::strstr(line, " 90% ");
    const char* c = std::strstr(line, " cnt ");
    if (!m || !a || !b || !c) continue;
    if (++lines == 1) continue;  // the first second holds the discovery
    mean.push_back(2 * std::atof(m + 6));
    p50.push_back(2 * std::atof(a + 5));
    p90.push_back(2 * std::atof(b + 5));
    r.round_trips += std::atol(c + 5);
  }
  pclose(out);
  if (p50.empty()) {
    r.error = "ddsperf printed no round trips (did ping and pong find each other?)";
    return r;
  }
  std::sort(p50.begin(), p50.end());
  std::sort(p90.begin(), p90.end());
  std::sort(mean.begin(), mean.end());
  r.p50_us = p50[p50.size() / 2];
  r.p90_us = p90[p90.size() / 2];
  r.mean_us = mean[mean.size() / 2];
  // one line per second
  if (r.round_trips > 0)
    r.rtt_from_count_us = 1e6 * static_cast<double>(p50.size()) / r.round_trips;
  return r;
}

void BM_Ddsperf(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  // the size of dfg's serialized sample: 64 B, or an image's pixels and about 64 B around them
  const int bytes = k == 0 ? 64 : (k == 1 ? 640 * 360 : 1024 * 1024) + 64;
  DdsperfRun r;
  for (auto _ : state) {
    r = run_ddsperf(bytes, 4);
    if (!r.error.empty()) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    state.SetIterationTime(r.p50_us / 1e6);
  }
  state.counters["p50_us"] = r.p50_us;
  state.counters["p90_us"] = r.p90_us;
  state.counters["mean_us"] = r.mean_us;
  state.counters["rtt_from_count_us"] = r.rtt_from_count_us;
  state.counters["round_trips"] = static_cast<double>(r.round_trips);
  if (g_dfg_p50[k] > 0) state.counters["dfg_over_ddsperf"] = g_dfg_p50[k] * 1e6 / r.p50_us;
  state.SetLabel(std::string(kPayloads[k].name) + " ddsperf, waitset, " + std::to_string(bytes) +
                 " B");
}
void BM_DfgSecure(benchmark::State& state) { run_dfg(state, g_side->secure.get(), " secure"); }

/// The map query round trip, plain and secure calls alternating in one loop (the query's
/// round trip is short enough for the machine's noise to swamp two separate runs).
void BM_QueryPlainAndSecure(benchmark::State& state) {
  Side& s = *g_side;
  auto q = std::make_shared<msg::MapQuery>();
  q->alpha = 0.3;
  std::vector<double> plain, secure;
  auto call = [&](Link& link, std::vector<double>& out) {
    auto t0 = Clock::now();
    auto r = link.client->call(q, from_seconds(1.0));
    if (!r.ok()) {
      state.SkipWithError(("call failed: " + r.error).c_str());
      return false;
    }
    out.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    return true;
  };
  for (auto _ : state) {
    if (!call(*s.plain, plain)) break;
    if (s.secure && !call(*s.secure, secure)) break;
    state.SetIterationTime(plain.back() + (secure.empty() ? 0.0 : secure.back()));
  }
  auto p50 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2] * 1e6;
  };
  state.counters["plain_p50_us"] = p50(plain);
  if (!s.secure) {
    state.SetLabel("map query (secure skipped: " + s.secure_missing + ")");
    return;
  }
  state.counters["secure_p50_us"] = p50(secure);
  state.counters["secure_over_plain"] = p50(secure) / p50(plain);
  state.SetLabel("map query, plain and secure alternating");
}

}  // namespace

// Interleaved so that machine noise hits all alike: bare, dfg and dfg secure for each payload
// in turn, then the map query plain and secure alternating.
BENCHMARK(BM_Bare)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DfgSecure)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareWaitset)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ddsperf)->Arg(0)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bare)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DfgSecure)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareWaitset)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ddsperf)->Arg(1)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bare)->Arg(2)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(2)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DfgSecure)->Arg(2)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ddsperf)->Arg(2)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryPlainAndSecure)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--echo") == 0) return echo_main(argc > 2 ? argv[2] : "");
  char self[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return 1;
  self[n] = 0;
  benchmark::Initialize(&argc, argv);
  if (!setup(self)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  teardown();
  benchmark::Shutdown();
  return 0;
}
