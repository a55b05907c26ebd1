// Hop latency of dfg's DDS transport against a bare Cyclone C writer and reader, side by side
// in one run, on loopback between two processes (this one and an echo child it starts).
//
//   bare: dds_write of the generated C sample; the echo's listener takes it (loan) and writes
//         it back; our listener takes the reply.
//   dfg:  dfg::dds::Publisher::publish(C++ message) (encode + write); the echo's Subscriber
//         decodes it into a C++ message and publishes it back; our Subscriber decodes the reply.
//
// One iteration is a round trip; the hop latency is half of it. Payloads: a 64 B message
// (dfg.msg.Trigger, 64 bytes serialized), a 640x360 gray image and a 1 MiB image. Counters:
// p50_us / p90_us of the round trip over all iterations.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/executor.hpp"
#include "dfg/msg/control.hpp"
#include "dfg/msg/image.hpp"
#include "dfg_control.h"
#include "dfg_image.h"

using namespace dfg;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kDomain = 199;

dds::HostSettings settings() {
  dds::HostSettings s = dds::parse_host_settings("bench", Value());
  s.domain = kDomain;
  return s;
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

int echo_main() {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  tune_process_allocator();
  dds::Participant p(settings(), "dfg:bench:echo");
  std::vector<std::unique_ptr<dds::Publisher>> pubs;
  std::vector<std::unique_ptr<dds::Subscriber>> subs;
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
    // dfg: decode into a C++ message, publish it back
    const dds::Codec& c = *dds::find_codec(pl.dfg_type);
    auto pub = std::make_unique<dds::Publisher>(p, "bench/dfg/pong/" + n, c, dds::TopicQos{});
    dds::Publisher* pp = pub.get();
    pubs.push_back(std::move(pub));
    subs.push_back(std::make_unique<dds::Subscriber>(p, "bench/dfg/ping/" + n, c, dds::TopicQos{},
                                                     [pp](MessagePtr m) { pp->publish(*m); }));
  }
  dds_delete_qos(q);
  char buf[16];
  while (read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }  // until the parent closes the pipe
  subs.clear();
  pubs.clear();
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

struct Side {
  std::unique_ptr<dds::Participant> p;
  // bare
  dds_entity_t bare_writer[3] = {}, bare_reader[3] = {};
  std::vector<std::uint8_t> bare_sample[3];
  dds::Arena bare_arena[3];
  void* bare_c[3] = {};
  MessagePtr msg[3];
  Waiter bare_wait[3];
  // dfg
  std::unique_ptr<dds::Publisher> pub[3];
  std::unique_ptr<dds::Subscriber> sub[3];
  Waiter dfg_wait[3];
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
  int in[2];
  if (pipe(in) != 0) return false;
  side->echo = fork();
  if (side->echo == 0) {
    dup2(in[0], STDIN_FILENO);
    close(in[1]);
    execl(self, self, "--echo", static_cast<char*>(nullptr));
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
    side->pub[k] =
        std::make_unique<dds::Publisher>(*side->p, "bench/dfg/ping/" + n, c, dds::TopicQos{});
    Waiter* w = &side->dfg_wait[k];
    side->sub[k] = std::make_unique<dds::Subscriber>(
        *side->p, "bench/dfg/pong/" + n, c, dds::TopicQos{}, [w](MessagePtr) { w->hit(); });
  }
  dds_qos_t* unused = q;
  dds_delete_qos(unused);
  // Wait until both directions of every pair are matched.
  auto end = Clock::now() + std::chrono::seconds(20);
  for (;;) {
    bool all = true;
    for (int k = 0; k < 3; ++k) {
      dds_publication_matched_status_t pm;
      dds_subscription_matched_status_t sm;
      dds_get_publication_matched_status(side->bare_writer[k], &pm);
      dds_get_subscription_matched_status(side->bare_reader[k], &sm);
      all = all && pm.current_count > 0 && sm.current_count > 0 && side->pub[k]->matched() > 0 &&
            side->sub[k]->matched() > 0;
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
  for (int k = 0; k < 3; ++k) {
    g_side->sub[k].reset();
    g_side->pub[k].reset();
    dds_delete(g_side->bare_reader[k]);
    dds_delete(g_side->bare_writer[k]);
  }
  g_side->p.reset();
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

void BM_Dfg(benchmark::State& state) {
  int k = static_cast<int>(state.range(0));
  Side& s = *g_side;
  std::vector<double> rt;
  for (auto _ : state) {
    std::uint64_t before;
    {
      std::lock_guard<std::mutex> lock(s.dfg_wait[k].mu);
      before = s.dfg_wait[k].count;
    }
    auto t0 = Clock::now();
    s.pub[k]->publish(*s.msg[k]);
    if (!s.dfg_wait[k].wait_past(before)) {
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

}  // namespace

// Interleaved so that machine noise hits both alike: bare and dfg for each payload in turn.
BENCHMARK(BM_Bare)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(0)->UseManualTime()->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bare)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(1)->UseManualTime()->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bare)->Arg(2)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dfg)->Arg(2)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--echo") == 0) return echo_main();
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
