// DDS Security of the drone link and the isolation of graphs by domain and partition, as a user
// runs them (`dfg run GRAPH --host H` processes on loopback):
// - with the files of tools/dds_security/make_security.sh, the camera and the operator's
//   velocity commands cross between drone and ground;
// - a participant without certificates on the same domain and partition (a plain `dfg run` of
//   the same graph, a plain `dfg topic echo`) reads no camera image and gets no velocity
//   command accepted by the drone;
// - a certified host cannot publish a topic its grant does not list;
// - two drones' graphs on one machine, on different partitions or domains, never cross-talk.
// The security cases are skipped with the reason where openssl or Cyclone's DDS Security
// plugins are absent.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "dfg/dds/host_link.hpp"
#include "dfg/dds/settings.hpp"
#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "processes.hpp"

using namespace dfg;
using namespace dfg::testproc;

namespace {

struct Env {
  Env() {
    setenv("DFG_PLUGIN_PATH", DFG_DDS_TEST_PLUGIN_DIR, 0);
    unsetenv("DFG_DDS_DOMAIN");  // these tests choose their domains (one of them two)
  }
} g_env;

Proc dfg_proc(const std::vector<std::string>& args, const std::string& log) {
  return spawn(DFG_BIN, args, log);
}

/// Why the DDS Security cases cannot run here ("" when they can).
std::string security_missing() {
  if (shell("command -v openssl") != 0) return "openssl is not installed (apt-get install openssl)";
  if (dds::security_plugins_dir({}).empty())
    return "Cyclone's DDS Security plugins (libdds_security_*.so) are not installed";
  return "";
}

/// The security files of one host, as make_security.sh lays them out in `keys`.
std::string security_yaml(const std::string& keys, const std::string& host) {
  return "{identity_ca: " + keys + "/identity_ca.pem, identity_certificate: " + keys + "/" + host +
         "/identity.pem, private_key: " + keys + "/" + host +
         "/identity_key.pem, permissions_ca: " + keys + "/permissions_ca.pem, governance: " + keys +
         "/governance.p7s, permissions: " + keys + "/permissions.p7s}";
}

constexpr int kLinkDomain = 201;
const char* kLinkPartition = "drone_7";

/// The drone link: the drone's camera goes to the ground, the ground's operator commands go to
/// the drone (all_types sources emit every message type; only these two cross). `keys`: the
/// security files, or "" for a plain graph. `swapped`: the camera on the ground, to check that
/// the ground's grant does not let it publish the camera.
std::string link_graph(const std::string& keys, bool swapped = false) {
  std::string host_settings = "{domain: " + std::to_string(kLinkDomain) +
                              ", partition: " + kLinkPartition + ", wait_for_peers: 5";
  auto host = [&](const std::string& h) {
    return "  " + h + ": " + host_settings +
           (keys.empty() ? "" : ", security: " + security_yaml(keys, h)) + "}\n";
  };
  std::string cam = swapped ? "ground" : "drone", cam_in = swapped ? "drone" : "ground";
  return "graph: drone_link\n"
         "hosts:\n" +
         host("drone") + host("ground") +
         "nodes:\n"
         "  camera: {type: all_types_source, host: " +
         cam +
         ", params: {count: 1000000, rate_hz: 50}}\n"
         "  operator: {type: all_types_source, host: ground, params: {count: 1000000, rate_hz: "
         "50}}\n"
         "  drone_in:\n"
         "    type: all_types_sink\n"
         "    host: drone\n"
         "    inputs: {velocity_command: operator/velocity_command}\n"
         "  ground_in:\n"
         "    type: all_types_sink\n"
         "    host: " +
         cam_in +
         "\n"
         "    inputs: {image: camera/image}\n";
}

/// A sink's report: port -> {received, mismatched}.
std::map<std::string, std::pair<long, long>> report(const std::string& path) {
  std::map<std::string, std::pair<long, long>> r;
  for (const auto& l : lines(path)) {
    std::istringstream s(l);
    std::string name;
    long n, bad;
    if (s >> name >> n >> bad) r[name] = {n, bad};
  }
  return r;
}

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DDS Security

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    missing_ = new std::string(security_missing());
    if (!missing_->empty()) return;
    dir_ = new TempDir();
    // The files a user makes for the graph, from the graph (its hosts' topics, domain and
    // partition), with the script the README describes.
    write_file(dir_->path + "/plain.yaml", link_graph(""));
    std::string out;
    int rc = shell(std::string(DFG_SOURCE_DIR) + "/tools/dds_security/make_security.sh " +
                       dir_->path + "/plain.yaml " + dir_->path + "/keys --dfg " + DFG_BIN,
                   &out);
    if (rc != 0) *missing_ = "";  // the tests fail on the check below, with the output
    script_rc_ = rc;
    script_out_ = new std::string(out);
    write_file(dir_->path + "/secure.yaml", link_graph(dir_->path + "/keys"));
    write_file(dir_->path + "/swapped.yaml", link_graph(dir_->path + "/keys", true));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete missing_;
    delete script_out_;
  }
  void SetUp() override {
    if (!missing_->empty()) GTEST_SKIP() << *missing_;
    ASSERT_EQ(script_rc_, 0) << *script_out_;
  }
  static std::string path(const std::string& f) { return dir_->path + "/" + f; }

  static TempDir* dir_;
  static std::string* missing_;
  static std::string* script_out_;
  static int script_rc_;
};
TempDir* Security::dir_ = nullptr;
std::string* Security::missing_ = nullptr;
std::string* Security::script_out_ = nullptr;
int Security::script_rc_ = 0;

TEST_F(Security, TheScriptGrantsEachHostOnlyTheTopicsItWritesAndReads) {
  std::string perms = slurp(path("keys/src/permissions.xml"));
  std::string gov = slurp(path("keys/src/governance.xml"));
  // The drone's grant: publishes the camera, subscribes the commands; the ground's the reverse.
  auto grant = [&](const std::string& host) {
    auto a = perms.find("<grant name=\"drone_link." + host + "\">");
    auto b = perms.find("</grant>", a);
    return a == std::string::npos ? std::string() : perms.substr(a, b - a);
  };
  std::string drone = grant("drone"), ground = grant("ground");
  ASSERT_FALSE(drone.empty()) << perms;
  ASSERT_FALSE(ground.empty()) << perms;
  auto section = [](const std::string& g, const std::string& kind) {
    auto a = g.find("<" + kind + ">");
    auto b = g.find("</" + kind + ">");
    return a == std::string::npos ? std::string() : g.substr(a, b - a);
  };
  EXPECT_TRUE(contains(section(drone, "publish"), "<topic>dfg/camera/image</topic>")) << drone;
  EXPECT_FALSE(contains(section(drone, "publish"), "velocity_command")) << drone;
  EXPECT_TRUE(contains(section(drone, "subscribe"), "<topic>dfg/operator/velocity_command</topic>"))
      << drone;
  EXPECT_FALSE(contains(section(drone, "subscribe"), "dfg/camera/image")) << drone;
  EXPECT_TRUE(contains(section(ground, "publish"), "<topic>dfg/operator/velocity_command</topic>"))
      << ground;
  EXPECT_FALSE(contains(section(ground, "publish"), "dfg/camera/image")) << ground;
  EXPECT_TRUE(contains(section(ground, "subscribe"), "<topic>dfg/camera/image</topic>")) << ground;
  for (const auto& g : {drone, ground}) {
    EXPECT_TRUE(contains(g, "<partition>drone_7</partition>")) << g;
    EXPECT_TRUE(contains(g, "<id>201</id>")) << g;
    EXPECT_TRUE(contains(g, "<default>DENY</default>")) << g;
  }
  EXPECT_TRUE(contains(gov, "<allow_unauthenticated_participants>false<")) << gov;
  EXPECT_TRUE(contains(gov, "<enable_join_access_control>true<")) << gov;
  EXPECT_TRUE(contains(gov, "<data_protection_kind>ENCRYPT<")) << gov;
  EXPECT_TRUE(contains(gov, "<metadata_protection_kind>ENCRYPT<")) << gov;
  // Signed by the permissions CA, and the identities by the identity CA.
  std::string o;
  EXPECT_EQ(shell("openssl smime -verify -in " + path("keys/permissions.p7s") + " -CAfile " +
                      path("keys/permissions_ca.pem") + " -out /dev/null",
                  &o),
            0)
      << o;
  EXPECT_EQ(shell("openssl verify -CAfile " + path("keys/identity_ca.pem") + " " +
                      path("keys/drone/identity.pem") + " " + path("keys/ground/identity.pem"),
                  &o),
            0)
      << o;
  EXPECT_NE(shell("openssl verify -CAfile " + path("keys/permissions_ca.pem") + " " +
                      path("keys/drone/identity.pem"),
                  &o),
            0)
      << "an identity must not verify against the other CA: " << o;
}

TEST_F(Security, WithCertificatesTheCameraAndTheCommandsCross) {
  Proc drone = dfg_proc({"run", path("secure.yaml"), "--host", "drone", "--duration", "9", "--set",
                         "drone_in.report=" + path("ok_drone.txt")},
                        path("ok_drone.log"));
  Proc ground = dfg_proc({"run", path("secure.yaml"), "--host", "ground", "--duration", "7",
                          "--set", "ground_in.report=" + path("ok_ground.txt")},
                         path("ok_ground.log"));
  EXPECT_EQ(wait_exit(ground, 40), 0) << slurp(path("ok_ground.log"));
  EXPECT_EQ(wait_exit(drone, 40), 0) << slurp(path("ok_drone.log"));
  std::string dlog = slurp(path("ok_drone.log")), glog = slurp(path("ok_ground.log"));
  EXPECT_TRUE(contains(dlog, "security on")) << dlog;
  EXPECT_TRUE(contains(glog, "security on")) << glog;
  auto d = report(path("ok_drone.txt")), g = report(path("ok_ground.txt"));
  // 50 Hz for the seconds both ran after the handshake (at least 2 even under the sanitizers
  // on a loaded machine): over 50 each way.
  EXPECT_GT(d["velocity_command"].first, 50) << dlog;
  EXPECT_EQ(d["velocity_command"].second, 0);
  EXPECT_GT(g["image"].first, 50) << glog;
  EXPECT_EQ(g["image"].second, 0);
}

TEST_F(Security, APlainParticipantCannotReadTheCameraNorCommandTheDrone) {
  // The drone with its certificates; on the same domain and partition a ground process of the
  // same graph without them, and a plain observer of the camera topic.
  Proc drone = dfg_proc({"run", path("secure.yaml"), "--host", "drone", "--duration", "8", "--set",
                         "drone_in.report=" + path("rogue_drone.txt")},
                        path("rogue_drone.log"));
  Proc rogue = dfg_proc({"run", path("plain.yaml"), "--host", "ground", "--duration", "6", "--set",
                         "ground_in.report=" + path("rogue_ground.txt")},
                        path("rogue_ground.log"));
  Proc echo =
      dfg_proc({"topic", "echo", "dfg/camera/image", "--domain", std::to_string(kLinkDomain),
                "--partition", kLinkPartition, "--duration", "6"},
               path("rogue_echo.log"));
  wait_exit(echo, 40);  // its status: whether it saw a writer at all (it must not, below)
  EXPECT_EQ(wait_exit(rogue, 40), 0) << slurp(path("rogue_ground.log"));
  EXPECT_EQ(wait_exit(drone, 40), 0) << slurp(path("rogue_drone.log"));
  std::string dlog = slurp(path("rogue_drone.log")), rlog = slurp(path("rogue_ground.log")),
              elog = slurp(path("rogue_echo.log"));
  // The rogue wrote commands all along, to nobody: its writer never matched the drone's reader.
  EXPECT_TRUE(contains(rlog, "not every remote reader or server appeared")) << rlog;
  EXPECT_TRUE(contains(rlog, "security off")) << rlog;
  auto d = report(path("rogue_drone.txt")), r = report(path("rogue_ground.txt"));
  ASSERT_TRUE(d.count("velocity_command")) << dlog;
  EXPECT_EQ(d["velocity_command"].first, 0) << dlog;  // the drone accepted none
  ASSERT_TRUE(r.count("image")) << rlog;
  EXPECT_EQ(r["image"].first, 0) << rlog;  // the rogue read no camera image
  EXPECT_FALSE(contains(elog, "stamp")) << elog;
  EXPECT_FALSE(contains(elog, "seq")) << elog;
}

TEST_F(Security, ACertifiedHostCannotPublishATopicItsGrantDoesNotList) {
  // The ground's own certificate, but a graph that has it publish the camera.
  Proc ground = dfg_proc({"run", path("swapped.yaml"), "--host", "ground", "--duration", "3"},
                         path("swapped.log"));
  int rc = wait_exit(ground, 40);
  std::string log = slurp(path("swapped.log"));
  EXPECT_NE(rc, 0) << log;
  EXPECT_TRUE(contains(log, "dfg/camera/image")) << log;
  EXPECT_TRUE(
      contains(log, "cannot create a writer on 'dfg/camera/image': Not Allowed By Security"))
      << log;
  EXPECT_TRUE(contains(log, "make_security.sh")) << log;  // what to do about it
}

// ---------------------------------------------------------------------------------------------
// Settings errors (no openssl needed: the files only have to exist)

TEST(SecuritySettings, AMissingFileIsNamedWithItsGraphLineAndRelativePathsAreTheGraphs) {
  TempDir tmp;
  const std::string& dir = tmp.path;
  std::system(("mkdir -p '" + dir + "/keys/drone'").c_str());
  for (const char* f : {"identity_ca.pem", "drone/identity.pem", "drone/identity_key.pem",
                        "permissions_ca.pem", "permissions.p7s"})
    write_file(dir + "/keys/" + f, "x");
  Catalog catalog = Catalog::from_search_path();
  ASSERT_NE(catalog.find("counter"), nullptr) << "demo plugin not found (DFG_PLUGIN_PATH)";
  write_file(dir + "/g.yaml",
             "graph: missing\n"
             "hosts:\n"
             "  drone:\n"
             "    security:\n"
             "      identity_ca: keys/identity_ca.pem\n"
             "      identity_certificate: keys/drone/identity.pem\n"
             "      private_key: keys/drone/identity_key.pem\n"
             "      permissions_ca: keys/permissions_ca.pem\n"
             "      governance: keys/governance.p7s\n"
             "      permissions: keys/permissions.p7s\n"
             "  ground: {}\n"
             "nodes:\n"
             "  counter: {type: counter, host: drone}\n"
             "  print: {type: printer, host: ground, inputs: {in: counter/out}}\n");
  GraphSpec g = load_graph(dir + "/g.yaml", catalog);  // the schema is satisfied
  try {
    dds::graph_host_settings(g);
    FAIL() << "a missing governance file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/g.yaml:9:19: hosts.drone.security.governance: no file '" + dir +
                  "/keys/governance.p7s' ('keys/governance.p7s' in "
                  "the graph file)");
  }
  // With the file there, every path is the graph folder's, absolute.
  write_file(dir + "/keys/governance.p7s", "x");
  auto hosts = dds::graph_host_settings(g);
  const auto& s = hosts.at("drone").security;
  EXPECT_TRUE(s.enabled());
  EXPECT_EQ(s.governance, dir + "/keys/governance.p7s");
  EXPECT_EQ(s.private_key, dir + "/keys/drone/identity_key.pem");
  EXPECT_FALSE(hosts.at("ground").security.enabled());
  if (!dds::security_plugins_dir({}).empty()) {
    std::string x = dds::cyclone_config(hosts.at("drone"));
    EXPECT_TRUE(contains(x, "<Governance>file:" + dir + "/keys/governance.p7s</Governance>")) << x;
    EXPECT_TRUE(contains(x, "libdds_security_auth.so\" initFunction=\"init_authentication\"")) << x;
    EXPECT_TRUE(contains(x, "<IdentityCertificate>file:" + dir + "/keys/drone/identity.pem<")) << x;
  }
  EXPECT_FALSE(contains(dds::cyclone_config(hosts.at("ground")), "<Security>"));
  // A plugin folder without the plugins is refused when the config is made, naming the key.
  dds::HostSettings bad = hosts.at("drone");
  bad.security.plugins = dir;
  EXPECT_THROW(dds::cyclone_config(bad), std::invalid_argument);
  // A whole config file of one's own would silently drop security: refused.
  Value::Map sec;
  for (const auto& [k, v] : g.hosts.at("drone").as_map().at("security").as_map())
    sec[k] = Value(dir + "/" + v.as_string());
  Value::Map with_file{{"security", Value(sec)}, {"config_file", Value(dir + "/cyclone.xml")}};
  try {
    dds::parse_host_settings("drone", Value(with_file));
    FAIL() << "security with config_file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "config_file")) << e.what();
  }
}

TEST(SecuritySettings, TheSchemaNamesMissingAndUnknownKeysAndBadPartitions) {
  Catalog catalog = Catalog::from_search_path();
  ASSERT_NE(catalog.find("counter"), nullptr);
  auto errors = [&](const std::string& host) {
    std::string text = "graph: s\nhosts:\n  drone: " + host +
                       "\n  ground: {}\nnodes:\n  c: {type: counter, host: drone}\n"
                       "  p: {type: printer, host: ground, inputs: {in: c/out}}\n";
    try {
      load_graph_text(text, "s.yaml", catalog);
    } catch (const GraphError& e) {
      std::string all;
      for (const auto& d : e.diagnostics()) all += d.str() + "\n";
      return all;
    }
    return std::string("(accepted)");
  };
  std::string e = errors(
      "{security: {identity_ca: a, identity_certificate: b, private_key: c, "
      "permissions_ca: d, governance: e}}");
  EXPECT_TRUE(contains(e, "s.yaml:3:")) << e;
  EXPECT_TRUE(contains(e, "hosts.drone.security")) << e;
  EXPECT_TRUE(contains(e, "permissions")) << e;
  e = errors(
      "{security: {identity_ca: a, identity_certificate: b, private_key: c, "
      "permissions_ca: d, governance: e, permissions: f, governence: g}}");
  EXPECT_TRUE(contains(e,
                       "unknown key 'governence' in 'hosts.drone.security' (expected one of: "
                       "identity_ca, identity_certificate, private_key, permissions_ca, "
                       "governance, permissions, plugins)"))
      << e;
  e = errors("{domian: 3}");
  EXPECT_TRUE(contains(e,
                       "unknown key 'domian' in 'hosts.drone' (expected one of: domain, "
                       "partition, security,"))
      << e;
  e = errors("{partition: 'drone*'}");
  EXPECT_TRUE(contains(e, "s.yaml:3:22: 'hosts.drone.partition':")) << e;
  EXPECT_TRUE(contains(e, "partition name")) << e;
  EXPECT_FALSE(contains(e, "port reference")) << e;
  e = errors("{domain: 231}");
  EXPECT_TRUE(contains(e, "'hosts.drone.domain'")) << e;
  EXPECT_EQ(errors("{partition: [drone_1, fleet], domain: 7}"), "(accepted)");
}

// ---------------------------------------------------------------------------------------------
// What the permissions grant is what the link creates

TEST(SecurityTopics, TheTopicsAHostIsGrantedAreTheOnesItsLinkCreates) {
  Catalog catalog = Catalog::from_search_path();
  ASSERT_NE(catalog.find("all_types_sink"), nullptr);
  GraphSpec g = load_graph_text(
      "graph: topics\n"
      "hosts: {drone: {domain: 205, wait_for_peers: 0, ros2_compatible: true}, ground: {domain: "
      "205, wait_for_peers: 0}}\n"
      "nodes:\n"
      "  cam: {type: all_types_source, host: drone}\n"
      "  op: {type: all_types_source, host: ground}\n"
      "  d_in: {type: all_types_sink, host: drone, inputs: {velocity_command: op/velocity_command, "
      "pose: op/pose}}\n"
      "  g_in: {type: all_types_sink, host: ground, inputs: {image: cam/image, imu: cam/imu}}\n"
      "  total: {type: accumulator, host: ground, inputs: {in: op/scalar}}\n"
      "  mon: {type: monitor, host: drone, clients: {total: total/total}}\n",
      "topics.yaml", catalog);
  auto topics = dds::graph_topics(g, catalog);
  for (const std::string host : {"drone", "ground"}) {
    GraphSpec copy = g;
    dds::HostLink link(copy, catalog, host);
    RunOptions o;
    o.host = host;
    Executor ex(copy, catalog, o);
    link.attach(ex);
    dds::HostTopics made;
    for (const auto& e : link.endpoints()) {
      using K = dds::LinkEndpoint::Kind;
      std::string base = e.topic.substr(0, e.topic.rfind('/'));  // services: ".../request"
      switch (e.kind) {
        case K::kWriter:
        case K::kRos2Mirror:
          made.publish.insert(e.topic);
          break;
        case K::kReader:
          made.subscribe.insert(e.topic);
          break;
        case K::kClient:
          made.publish.insert(e.topic);
          made.subscribe.insert(base + "/reply");
          break;
        case K::kServer:
          made.subscribe.insert(e.topic);
          made.publish.insert(base + "/reply");
          break;
      }
    }
    link.close();
    EXPECT_EQ(topics[host].publish, made.publish) << host;
    EXPECT_EQ(topics[host].subscribe, made.subscribe) << host;
  }
  EXPECT_TRUE(topics["drone"].publish.count("dfg/cam/image"));
  EXPECT_TRUE(topics["drone"].publish.count("rt/dfg/cam/image"));  // the ROS 2 mirror
  EXPECT_TRUE(topics["drone"].publish.count("dfg/total/total/request"));
  EXPECT_TRUE(topics["drone"].subscribe.count("dfg/op/velocity_command"));
  EXPECT_TRUE(topics["ground"].publish.count("dfg/total/total/reply"));
  EXPECT_FALSE(topics["ground"].publish.count("dfg/cam/image"));
}

// ---------------------------------------------------------------------------------------------
// Two drones on one machine

namespace {

/// A drone's split graph: `count` values from the drone's counter to the ground's printer.
std::string drone_graph(const std::string& name, int domain, const std::string& partition,
                        int count, const std::string& file) {
  std::string part = partition.empty() ? "" : ", partition: " + partition;
  return "graph: " + name +
         "\n"
         "hosts:\n"
         "  drone: {domain: " +
         std::to_string(domain) + part +
         ", wait_for_peers: 20}\n"
         "  ground: {domain: " +
         std::to_string(domain) + part +
         "}\n"
         "nodes:\n"
         "  counter: {type: counter, host: drone, params: {count: " +
         std::to_string(count) +
         ", rate_hz: 50}}\n"
         "  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {file: " +
         file + "}}\n";
}

std::vector<double> printed(const std::string& path) {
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

/// Launches both graphs at once; each ground must have printed exactly its own drone's values.
void expect_no_cross_talk(const std::string& dir, int domain_a, const std::string& part_a,
                          int domain_b, const std::string& part_b) {
  write_file(dir + "/a.yaml", drone_graph("drone_a", domain_a, part_a, 120, dir + "/a.txt"));
  write_file(dir + "/b.yaml", drone_graph("drone_b", domain_b, part_b, 170, dir + "/b.txt"));
  Proc a = dfg_proc({"launch", dir + "/a.yaml"}, dir + "/a.log");
  Proc b = dfg_proc({"launch", dir + "/b.yaml"}, dir + "/b.log");
  EXPECT_EQ(wait_exit(a, 60), 0) << slurp(dir + "/a.log");
  EXPECT_EQ(wait_exit(b, 60), 0) << slurp(dir + "/b.log");
  for (auto [name, n] : {std::pair<const char*, int>{"a", 120}, {"b", 170}}) {
    auto v = printed(dir + "/" + name + ".txt");
    ASSERT_EQ(v.size(), static_cast<std::size_t>(n))
        << name << ": " << slurp(dir + "/" + name + ".log");
    for (int k = 0; k < n; ++k) EXPECT_EQ(v[k], k) << name << " sample " << k;
  }
}

}  // namespace

TEST(Isolation, TwoDronesOnOneDomainWithDifferentPartitionsNeverCrossTalk) {
  TempDir tmp;
  expect_no_cross_talk(tmp.path, 207, "drone_a", 207, "drone_b");
}

TEST(Isolation, TwoDronesOnDifferentDomainsNeverCrossTalk) {
  TempDir tmp;
  expect_no_cross_talk(tmp.path, 208, "", 209, "");
}

TEST(Isolation, TheSameGraphTwiceOnOnePartitionDoesCrossTalk) {
  // The control: without distinct partitions (or domains) the two grounds see both drones, so
  // the checks above can fail.
  TempDir tmp;
  const std::string& dir = tmp.path;
  write_file(dir + "/a.yaml", drone_graph("drone_a", 206, "", 120, dir + "/a.txt"));
  write_file(dir + "/b.yaml", drone_graph("drone_b", 206, "", 170, dir + "/b.txt"));
  Proc a = dfg_proc({"launch", dir + "/a.yaml"}, dir + "/a.log");
  Proc b = dfg_proc({"launch", dir + "/b.yaml"}, dir + "/b.log");
  wait_exit(a, 60);
  wait_exit(b, 60);
  auto va = printed(dir + "/a.txt"), vb = printed(dir + "/b.txt");
  EXPECT_GT(va.size() + vb.size(), 290u) << slurp(dir + "/a.log") << slurp(dir + "/b.log");
}
