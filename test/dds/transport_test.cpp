// The DDS transport between processes on loopback, as a user runs it (`dfg run GRAPH --host H`):
// every message type crosses; a service call crosses and returns; a client times out cleanly
// when the server process is gone; bad samples from the wire are dropped and counted; the ground
// process killed and restarted while the drone side runs on.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "dfg/dds/host_link.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg_image.h"
#include "dfg_pose.h"
#include "messages.hpp"
#include "processes.hpp"

using namespace dfg;
using namespace std::chrono_literals;

namespace {

struct Env {
  Env() { setenv("DFG_PLUGIN_PATH", DFG_DDS_TEST_PLUGIN_DIR, 0); }
} g_env;

using testproc::lines;
using testproc::Proc;
using testproc::slurp;
using testproc::TempDir;
using testproc::wait_exit;
using testproc::write_file;

/// `dfg` with arguments, output to `log`, in a process group of its own.
Proc spawn(const std::vector<std::string>& args, const std::string& log) {
  return testproc::spawn(DFG_BIN, args, log);
}

/// The values a demo printer wrote ('stamp seq value' lines).
std::vector<double> printed_values(const std::string& path) {
  std::vector<double> v;
  for (const auto& l : lines(path)) {
    std::istringstream s(l);
    long long stamp;
    unsigned long long seq;
    double x;
    if (s >> stamp >> seq >> x) v.push_back(x);
  }
  return v;
}

/// The values a demo printer logged ("[print] stamp ... value V"; the log is written at once,
/// unlike its file, which a killed process never flushes).
std::vector<double> logged_values(const std::string& log) {
  std::vector<double> v;
  for (const auto& l : lines(log)) {
    if (l.find("[print] stamp") == std::string::npos) continue;
    std::size_t at = l.rfind("value ");
    if (at != std::string::npos) v.push_back(std::atof(l.c_str() + at + 6));
  }
  return v;
}

bool wait_for(const std::function<bool()>& pred, double timeout) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

const char* kTypes[] = {"scalar",
                        "image",
                        "imu",
                        "pose",
                        "key_image",
                        "features",
                        "matches",
                        "relative_pose",
                        "point_cloud",
                        "mesh",
                        "map_query",
                        "map_query_result",
                        "velocity_command",
                        "controller_state",
                        "trigger",
                        "ground_truth_state",
                        "occupancy_map"};

}  // namespace

TEST(Transport, EveryMessageTypeCrossesBetweenTwoProcesses) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  std::string inputs;
  for (const char* t : kTypes) inputs += std::string(inputs.empty() ? "" : ", ") + t + ": src/" + t;
  write_file(dir + "/g.yaml",
             "graph: all_types\n"
             "hosts:\n"
             "  producer: {domain: 151, wait_for_peers: 20}\n"
             "  consumer: {domain: 151}\n"
             "nodes:\n"
             "  src:\n"
             "    type: all_types_source\n"
             "    host: producer\n"
             "    params: {count: 9, rate_hz: 20, large: true}\n"
             "  sink:\n"
             "    type: all_types_sink\n"
             "    host: consumer\n"
             "    params: {large: true, report: " +
                 dir +
                 "/report.txt}\n"
                 "    inputs: {" +
                 inputs + "}\n");
  Proc consumer = spawn({"run", dir + "/g.yaml", "--host", "consumer", "--duration", "60"},
                        dir + "/consumer.log");
  Proc producer = spawn({"run", dir + "/g.yaml", "--host", "producer"}, dir + "/producer.log");
  EXPECT_EQ(wait_exit(producer, 60), 0) << slurp(dir + "/producer.log");
  EXPECT_EQ(wait_exit(consumer, 30), 0) << slurp(dir + "/consumer.log");
  std::string clog = slurp(dir + "/consumer.log");
  EXPECT_NE(clog.find("the remote producers have gone"), std::string::npos) << clog;
  std::map<std::string, std::pair<long, long>> got;
  for (const auto& l : lines(dir + "/report.txt")) {
    std::istringstream s(l);
    std::string name;
    long n, bad;
    if (s >> name >> n >> bad) got[name] = {n, bad};
  }
  ASSERT_EQ(got.size(), 17u) << clog;
  for (const char* t : kTypes) {
    EXPECT_EQ(got[t].first, 9) << t << " samples received\n" << clog;
    EXPECT_EQ(got[t].second, 0) << t << " samples that differ from what was sent\n" << clog;
  }
  EXPECT_EQ(clog.find("dds_dropped"), std::string::npos) << clog;
}

TEST(Transport, AServiceCallCrossesHostsAndReturns) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  write_file(dir + "/g.yaml",
             "graph: service_split\n"
             "hosts:\n"
             "  server: {domain: 152}\n"
             "  client: {domain: 152, wait_for_peers: 20}\n"
             "nodes:\n"
             "  counter: {type: counter, host: server, params: {count: 300, rate_hz: 100}}\n"
             "  total: {type: accumulator, host: server, inputs: {in: counter/out}}\n"
             "  monitor:\n"
             "    type: monitor\n"
             "    host: client\n"
             "    clients: {total: total/total}\n"
             // 2 s: under ThreadSanitizer (5-15x slower) the first call across the hosts took more
             // than 500 ms once in a full CI run (the client's own timer overran 14 times)
             "    params: {rate_hz: 20, count: 10, timeout_ms: 2000}\n"
             "  print: {type: printer, host: client, inputs: {in: monitor/reply}, params: {file: " +
                 dir + "/replies.txt}}\n");
  Proc server = spawn({"run", dir + "/g.yaml", "--host", "server"}, dir + "/server.log");
  Proc client = spawn({"run", dir + "/g.yaml", "--host", "client"}, dir + "/client.log");
  EXPECT_EQ(wait_exit(client, 30), 0) << slurp(dir + "/client.log");
  EXPECT_EQ(wait_exit(server, 30), 0) << slurp(dir + "/server.log");
  std::string clog = slurp(dir + "/client.log");
  auto v = printed_values(dir + "/replies.txt");
  ASSERT_EQ(v.size(), 10u) << clog;
  // Each reply is the server's running sum of 0, 1, 2, ... (a request of value 0 adds nothing):
  // a triangular number, never decreasing, at most the sum of all 300 values.
  for (std::size_t k = 0; k < v.size(); ++k) {
    double n = std::round((std::sqrt(8 * v[k] + 1) - 1) / 2);
    EXPECT_EQ(n * (n + 1) / 2, v[k]) << "reply " << k << " is not a running sum of the counter";
    if (k) {
      EXPECT_GE(v[k], v[k - 1]);
    }
    EXPECT_LE(v[k], 299.0 * 300 / 2);
  }
  EXPECT_EQ(clog.find("call_"), std::string::npos) << "a call failed:\n" << clog;
  EXPECT_NE(clog.find("calls dfg/total/total/request"), std::string::npos) << clog;
  EXPECT_NE(slurp(dir + "/server.log").find("serves dfg/total/total/request"), std::string::npos);
}

TEST(Transport, AClientTimesOutCleanlyWhenTheServerProcessIsGone) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  write_file(dir + "/g.yaml",
             "graph: service_split\n"
             "hosts:\n"
             "  server: {domain: 153, lease_duration: 1}\n"
             "  client: {domain: 153, wait_for_peers: 20, lease_duration: 1}\n"
             "nodes:\n"
             "  counter: {type: counter, host: server, params: {count: 0, rate_hz: 100}}\n"
             "  total: {type: accumulator, host: server, inputs: {in: counter/out}}\n"
             "  monitor:\n"
             "    type: monitor\n"
             "    host: client\n"
             "    clients: {total: total/total}\n"
             "    params: {rate_hz: 10, count: 25, timeout_ms: 200}\n"
             "  print: {type: printer, host: client, inputs: {in: monitor/reply}, params: {file: " +
                 dir + "/replies.txt}}\n");
  Proc server = spawn({"run", dir + "/g.yaml", "--host", "server"}, dir + "/server.log");
  Proc client = spawn({"run", dir + "/g.yaml", "--host", "client"}, dir + "/client.log");
  // Some replies arrive; then the server process dies without a goodbye.
  ASSERT_TRUE(wait_for([&] { return logged_values(dir + "/client.log").size() >= 3; }, 20))
      << slurp(dir + "/client.log");
  kill(server.pid, SIGKILL);
  wait_exit(server, 5);
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(wait_exit(client, 30), 0) << slurp(dir + "/client.log");
  double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string clog = slurp(dir + "/client.log");
  auto replies = lines(dir + "/replies.txt");
  EXPECT_GE(replies.size(), 3u);
  EXPECT_LT(replies.size(), 25u);
  // Every call after the kill timed out (each after its 200 ms), counted by the monitor node.
  EXPECT_NE(clog.find("call failed: timeout"), std::string::npos) << clog;
  std::size_t at = clog.find("call_timeout");
  ASSERT_NE(at, std::string::npos) << clog;
  long timeouts = std::atol(clog.c_str() + clog.find_first_of("0123456789", at + 12));
  EXPECT_EQ(static_cast<std::size_t>(timeouts) + replies.size(), 25u) << clog;
  EXPECT_GE(took, 0.2 * static_cast<double>(timeouts) * 0.9) << "timeouts returned early";
  EXPECT_LT(took, 20.0);
}

TEST(Transport, BadSamplesFromTheWireAreDroppedAndCounted) {
  // The consumer host runs in this process; a bare C writer plays a broken producer.
  Catalog catalog = Catalog::from_search_path();
  ASSERT_NE(catalog.find("all_types_sink"), nullptr) << "test plugin not found (DFG_PLUGIN_PATH)";
  TempDir tmp;
  const std::string& dir = tmp.path;
  GraphSpec g = load_graph_text(
      "graph: bad_samples\n"
      "hosts:\n"
      "  producer: {domain: 154}\n"
      "  consumer: {domain: 154}\n"
      "nodes:\n"
      "  src: {type: all_types_source, host: producer}\n"
      "  sink:\n"
      "    type: all_types_sink\n"
      "    host: consumer\n"
      "    params: {report: " +
          dir +
          "/report.txt}\n"
          "    inputs: {image: src/image, pose: src/pose}\n",
      "bad_samples.yaml", catalog);
  dds::HostLink link(g, catalog, "consumer");
  RunOptions o;
  o.host = "consumer";
  o.duration = 20;
  Executor ex(g, catalog, o);
  link.attach(ex);
  RunResult result;
  std::thread runner([&] { result = ex.run(); });

  {
    dds::Participant raw(link.settings(), "dfg:test:raw");
    dds_entity_t ti = raw.topic("dfg/src/image", &dfg_msg_Image_desc);
    dds_entity_t tp = raw.topic("dfg/src/pose", &dfg_msg_Pose_desc);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_entity_t wi = dds_create_writer(raw.handle(), ti, q, nullptr);
    dds_entity_t wp = dds_create_writer(raw.handle(), tp, q, nullptr);
    dds_delete_qos(q);
    ASSERT_GT(wi, 0);
    ASSERT_GT(wp, 0);
    ASSERT_TRUE(wait_for(
        [&] {
          dds_publication_matched_status_t a, b;
          dds_get_publication_matched_status(wi, &a);
          dds_get_publication_matched_status(wp, &b);
          return a.current_count > 0 && b.current_count > 0;
        },
        10));
    std::this_thread::sleep_for(100ms);
    std::vector<std::uint8_t> px(64 * 36);
    auto image = [&](int w, int h, int step, std::uint64_t seq) {
      dfg_msg_Image c{};
      c.header = {static_cast<std::int64_t>(seq) * 1000, seq};
      c.frame_id = const_cast<char*>("camera");
      c.width = w;
      c.height = h;
      c.step = step;
      c.data = {static_cast<std::uint32_t>(px.size()), static_cast<std::uint32_t>(px.size()),
                px.data(), false};
      EXPECT_EQ(dds_write(wi, &c), DDS_RETCODE_OK);
    };
    // (the sink also compares the good ones with what all_types_source would send, and warns)
    image(64, 36, 64, 1);         // good
    image(64, 360, 64, 2);        // 360 rows do not fit: inconsistent
    image(100000, 1, 100000, 3);  // oversize
    image(64, 36, 64, 4);         // good
    dfg_msg_Pose p{};
    p.T.R[0] = p.T.R[4] = p.T.R[8] = 1;
    p.frame_id = const_cast<char*>("world");
    p.header.seq = 1;
    EXPECT_EQ(dds_write(wp, &p), DDS_RETCODE_OK);  // good
    p.T.t[2] = std::nan("");
    p.header.seq = 2;
    EXPECT_EQ(dds_write(wp, &p), DDS_RETCODE_OK);  // NaN: dropped
    dds_wait_for_acks(wi, DDS_SECS(2));
    dds_wait_for_acks(wp, DDS_SECS(2));
    std::this_thread::sleep_for(200ms);
  }  // the raw producer leaves: the consumer host ends by itself
  runner.join();
  link.close();
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_EQ(result.stop_reason, "sources finished");
  auto c = link.counters();
  EXPECT_EQ(c["dds_dropped_inconsistent/dfg/src/image"], 1);
  EXPECT_EQ(c["dds_dropped_oversize/dfg/src/image"], 1);
  EXPECT_EQ(c["dds_dropped_nan/dfg/src/pose"], 1);
  // The node side: the good samples arrived, and the drops are in the run's metrics too.
  std::map<std::string, long> received;
  for (const auto& l : lines(dir + "/report.txt")) {
    std::istringstream s(l);
    std::string name;
    long n, bad;
    if (s >> name >> n >> bad) received[name] = n;
  }
  EXPECT_EQ(received["image"], 2);
  EXPECT_EQ(received["pose"], 1);
  bool in_metrics = false;
  for (const auto& m : result.metrics)
    if (m.id == dds::HostLink::kNodeId)
      in_metrics = m.counters.count("dds_dropped_nan/dfg/src/pose") > 0;
  EXPECT_TRUE(in_metrics) << format_metrics(result.metrics);
}

TEST(Transport, TheGroundProcessKilledAndRestartedWhileTheDroneRunsOn) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  write_file(dir + "/g.yaml",
             "graph: restart\n"
             "hosts:\n"
             "  drone: {domain: 155, wait_for_peers: 20}\n"
             "  ground: {domain: 155}\n"
             "nodes:\n"
             "  counter: {type: counter, host: drone, params: {count: 300, rate_hz: 50}}\n"
             "  print: {type: printer, host: ground, inputs: {in: counter/out}}\n");
  auto ground = [&](const char* name) {
    return spawn({"run", dir + "/g.yaml", "--host", "ground", "--set",
                  std::string("print.file=") + dir + "/" + name + ".txt", "--duration", "60"},
                 dir + "/" + name + ".log");
  };
  Proc a = ground("a");
  Proc drone = spawn({"run", dir + "/g.yaml", "--host", "drone"}, dir + "/drone.log");
  ASSERT_TRUE(wait_for([&] { return logged_values(dir + "/a.log").size() >= 50; }, 20))
      << slurp(dir + "/a.log");
  kill(a.pid, SIGKILL);  // no clean shutdown: the drone learns of it from the lease only
  wait_exit(a, 5);
  std::this_thread::sleep_for(500ms);
  Proc b = ground("b");
  EXPECT_EQ(wait_exit(drone, 30), 0) << slurp(dir + "/drone.log");
  EXPECT_EQ(wait_exit(b, 30), 0) << slurp(dir + "/b.log");
  std::string dlog = slurp(dir + "/drone.log");
  EXPECT_NE(dlog.find("sources finished"), std::string::npos) << dlog;
  EXPECT_EQ(dlog.find("dds_write_failed"), std::string::npos) << dlog;
  auto va = logged_values(dir + "/a.log");  // its file was never flushed: it was killed
  auto vb = printed_values(dir + "/b.txt");
  EXPECT_EQ(logged_values(dir + "/b.log"), vb);
  ASSERT_GE(va.size(), 50u);
  ASSERT_GE(vb.size(), 50u) << slurp(dir + "/b.log");
  for (std::size_t k = 0; k < va.size(); ++k)
    EXPECT_EQ(va[k], static_cast<double>(k)) << "first ground, sample " << k;
  // The second ground process gets the drone's stream from when it joined, to the end.
  EXPECT_GT(vb.front(), va.back());
  for (std::size_t k = 1; k < vb.size(); ++k)
    EXPECT_EQ(vb[k], vb[k - 1] + 1) << "second ground, sample " << k;
  EXPECT_EQ(vb.back(), 299.0);
}

TEST(Transport, AnEdgeDeadlineMissIsCountedOnBothSides) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  write_file(dir + "/g.yaml",
             "graph: deadline\n"
             "hosts:\n"
             "  drone: {domain: 156, wait_for_peers: 20}\n"
             "  ground: {domain: 156}\n"
             "nodes:\n"
             "  counter: {type: counter, host: drone, params: {count: 6, rate_hz: 5}}\n"
             "  print:\n"
             "    type: printer\n"
             "    host: ground\n"
             "    inputs: {in: {from: counter/out, deadline: 0.05}}\n");
  Proc ground =
      spawn({"run", dir + "/g.yaml", "--host", "ground", "--duration", "30"}, dir + "/ground.log");
  Proc drone = spawn({"run", dir + "/g.yaml", "--host", "drone"}, dir + "/drone.log");
  EXPECT_EQ(wait_exit(drone, 30), 0) << slurp(dir + "/drone.log");
  EXPECT_EQ(wait_exit(ground, 30), 0) << slurp(dir + "/ground.log");
  // Samples 200 ms apart on an edge that expects one every 50 ms.
  std::string glog = slurp(dir + "/ground.log"), dlog = slurp(dir + "/drone.log");
  EXPECT_NE(glog.find("dds_deadline_missed/dfg/counter/out"), std::string::npos) << glog;
  EXPECT_NE(dlog.find("dds_deadline_missed_offered/dfg/counter/out"), std::string::npos) << dlog;
  EXPECT_NE(glog.find("received 6 values"), std::string::npos) << glog;
}

TEST(Transport, QosFollowsTheEdge) {
  Catalog catalog = Catalog::from_search_path();
  ASSERT_NE(catalog.find("all_types_sink"), nullptr);
  GraphSpec g = load_graph_text(
      "graph: qos\n"
      "hosts: {producer: {domain: 157}, consumer: {domain: 157}}\n"
      "nodes:\n"
      "  src: {type: all_types_source, host: producer}\n"
      "  sink:\n"
      "    type: all_types_sink\n"
      "    host: consumer\n"
      "    inputs:\n"
      "      image: {from: src/image, queue: 1}\n"
      "      pose: {from: src/pose, queue: 1}\n"
      "      point_cloud: src/point_cloud\n"
      "  local: {type: all_types_sink, host: producer, inputs: {image: src/image}}\n",
      "qos.yaml", catalog);
  GraphSpec g2 = g;
  dds::HostLink consumer(g, catalog, "consumer");
  RunOptions oc;
  oc.host = "consumer";
  Executor ex(g, catalog, oc);
  consumer.attach(ex);
  std::map<std::string, bool> reliable;
  for (const auto& e : consumer.endpoints()) reliable[e.topic] = e.reliable;
  // A camera image that only wants the newest frame may be lost; everything else is reliable.
  EXPECT_FALSE(reliable.at("dfg/src/image"));
  EXPECT_TRUE(reliable.at("dfg/src/pose"));
  EXPECT_TRUE(reliable.at("dfg/src/point_cloud"));
  // The producer writes only what crosses (not the image's local consumer), image best effort.
  dds::HostLink producer(g2, catalog, "producer");
  RunOptions op;
  op.host = "producer";
  Executor ex2(g2, catalog, op);
  producer.attach(ex2);
  std::map<std::string, std::string> written;
  for (const auto& e : producer.endpoints())
    if (e.kind == dds::LinkEndpoint::Kind::kWriter)
      written[e.topic] = e.peer + (e.reliable ? "" : " (best effort)");
  EXPECT_EQ(written.size(), 3u);
  EXPECT_EQ(written["dfg/src/image"], "sink/image (best effort)");
  EXPECT_EQ(written["dfg/src/pose"], "sink/pose");
}

TEST(Transport, AGraphWithoutHostsOrAnUnknownHostIsRefused) {
  Catalog catalog = Catalog::from_search_path();
  GraphSpec one =
      load_graph_text("graph: one\nnodes:\n  c: {type: counter}\n", "one.yaml", catalog);
  EXPECT_THROW(dds::HostLink(one, catalog, "drone"), std::invalid_argument);
  GraphSpec two =
      load_graph_text("graph: two\nhosts: {a: {}, b: {}}\nnodes:\n  c: {type: counter, host: a}\n",
                      "two.yaml", catalog);
  try {
    dds::HostLink link(two, catalog, "c");
    FAIL() << "an unknown host was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no host 'c' (the graph declares: a, b)"),
              std::string::npos)
        << e.what();
  }
  GraphSpec split = load_graph_text(
      "graph: s\nhosts: {a: {domain: 1}, b: {domain: 2}}\nnodes:\n"
      "  c: {type: counter, host: a}\n  p: {type: printer, host: b, inputs: {in: c/out}}\n",
      "s.yaml", catalog);
  try {
    dds::HostLink link(split, catalog, "a");
    FAIL() << "hosts in different domains were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("different DDS domains"), std::string::npos) << e.what();
  }
}
