// NodeEnv: what a node's constructor learns of where it runs (graph folder, host, logger, path
// resolution), from the executor and from NodeRunner; nodes with only a Params constructor go on
// working unchanged.
#include <gtest/gtest.h>
#include <spdlog/logger.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/node.hpp"
#include "dfg/node_env.hpp"
#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "dfg_msg/scalar.hpp"

namespace {

namespace fs = std::filesystem;

// A folder of its own per test, removed at the end.
class TempFolder {
 public:
  explicit TempFolder(const std::string& name)
      : path_(fs::path(testing::TempDir()) / ("dfg_env_" + name + "_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path() const { return path_.string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
  }

 private:
  fs::path path_;
};

// Takes the environment: reports what it saw through its counters (1 = as expected).
class EnvProbe final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.source();
    c.output<dfg::msg::Scalar>("out");
    c.param<std::string>("file", "", "a path parameter");
    c.param<std::string>("expect_file", "", "where `file` must resolve to");
    c.param<std::string>("expect_dir", "", "the graph folder the node must see");
    c.param<std::string>("expect_host", "", "the host the node must see");
  }
  EnvProbe(const dfg::Params& p, const dfg::NodeEnv& env)
      : dir_ok_(env.graph_dir() == p.get<std::string>("expect_dir")),
        host_ok_(env.host() == p.get<std::string>("expect_host")),
        file_ok_(env.resolve_path(p.get<std::string>("file")) == p.get<std::string>("expect_file")),
        resolved_(env.resolve_path(p.get<std::string>("file"))),
        graph_dir_(env.graph_dir()) {
    env.log().debug("constructed");  // the logger works in the constructor already
  }
  void start(dfg::Context& ctx) override {
    ctx.count("dir_ok", dir_ok_);
    ctx.count("host_ok", host_ok_);
    ctx.count("file_ok", file_ok_);
    ctx.finish();
  }
  void process(dfg::Context&) override {}
  const std::string& resolved() const { return resolved_; }
  const std::string& graph_dir() const { return graph_dir_; }

 private:
  bool dir_ok_, host_ok_, file_ok_;
  std::string resolved_, graph_dir_;
};

// The constructor of every node written before NodeEnv.
class ParamsOnly final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<dfg::msg::Scalar>("in");
    c.param<double>("k", 2.0, "factor");
  }
  explicit ParamsOnly(const dfg::Params& p) : k_(p.get<double>("k")) {}
  void process(dfg::Context& ctx) override { ctx.count("seen", static_cast<std::int64_t>(k_)); }

 private:
  double k_;
};

TEST(NodeEnv, ResolvePathPrefersTheGraphFolderThenTheWorkingDirectory) {
  TempFolder dir("resolve");
  dir.write("scene.yaml", "x: 1\n");
  fs::create_directories(fs::path(dir.path()) / "data");
  const dfg::NodeEnv env(dir.path(), "", nullptr);
  EXPECT_EQ(env.resolve_path("scene.yaml"), (fs::path(dir.path()) / "scene.yaml").string());
  EXPECT_EQ(env.resolve_path("./data"), (fs::path(dir.path()) / "data").string());
  EXPECT_EQ(env.resolve_path("missing.yaml"), "missing.yaml");  // the working directory's
  EXPECT_EQ(env.resolve_path("/etc/hostname"), "/etc/hostname");
  EXPECT_EQ(env.resolve_path(""), "");
  const dfg::NodeEnv none;  // no graph file: as given
  EXPECT_EQ(none.graph_dir(), "");
  EXPECT_EQ(none.host(), "");
  EXPECT_EQ(none.resolve_path("scene.yaml"), "scene.yaml");
}

TEST(NodeEnv, DfgTypeChoosesTheConstructorTheClassHas) {
  static_assert(std::is_constructible_v<EnvProbe, const dfg::Params&, const dfg::NodeEnv&>);
  static_assert(!std::is_constructible_v<ParamsOnly, const dfg::Params&, const dfg::NodeEnv&>);
  dfg::Catalog c;
  c.add(DFG_TYPE(EnvProbe, "env_probe"), "test");
  c.add(DFG_TYPE(ParamsOnly, "params_only"), "test");
  EXPECT_TRUE(c.failures().empty());
  ASSERT_TRUE(c.find("env_probe") && c.find("params_only"));
  auto node = c.find("params_only")->create(dfg::Params{{"k", dfg::Value(3.0)}}, dfg::NodeEnv());
  EXPECT_NE(node, nullptr);
}

TEST(NodeEnv, NodeRunnerPassesTheEnvironment) {
  TempFolder dir("runner");
  dir.write("calib.yaml", "k: 1\n");
  const std::string expect = (fs::path(dir.path()) / "calib.yaml").string();
  auto r =
      dfg::testing::NodeRunner::of<EnvProbe>({{"file", dfg::Value("calib.yaml")},
                                              {"expect_file", dfg::Value(expect)},
                                              {"expect_dir", dfg::Value(dir.path())},
                                              {"expect_host", dfg::Value("drone")}},
                                             "probe", dfg::NodeEnv(dir.path(), "drone", nullptr));
  EXPECT_EQ(r.node_as<EnvProbe>().resolved(), expect);
  EXPECT_EQ(r.node_as<EnvProbe>().graph_dir(), dir.path());
  r.start();
  EXPECT_EQ(r.counter("dir_ok"), 1);
  EXPECT_EQ(r.counter("host_ok"), 1);
  EXPECT_EQ(r.counter("file_ok"), 1);
  // and without one: the working directory
  auto plain = dfg::testing::NodeRunner::of<EnvProbe>({{"file", dfg::Value("calib.yaml")}});
  EXPECT_EQ(plain.node_as<EnvProbe>().resolved(), "calib.yaml");
  EXPECT_EQ(plain.node_as<EnvProbe>().graph_dir(), "");
}

TEST(NodeEnv, TheExecutorGivesEachNodeItsGraphFolderAndHost) {
  TempFolder dir("executor");
  dir.write("table.csv", "1,2\n");
  const std::string expect = (fs::path(dir.path()) / "table.csv").string();
  dir.write("g.yaml",
            "graph: env\nclock: deterministic\nnodes:\n  probe:\n    type: env_probe\n"
            "    params: {file: table.csv, expect_file: '" +
                expect + "', expect_dir: '" + dir.path() +
                "'}\n  k:\n    type: params_only\n    inputs: {in: probe/out}\n");
  dfg::Catalog c;
  c.add(DFG_TYPE(EnvProbe, "env_probe"), "test");
  c.add(DFG_TYPE(ParamsOnly, "params_only"), "test");
  const dfg::GraphSpec g = dfg::load_graph(dir.path() + "/g.yaml", c);
  auto r = dfg::Executor(g, c).run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_FALSE(r.metrics.empty());
  const auto& m = r.metrics[0];
  ASSERT_EQ(m.id, "probe");
  EXPECT_EQ(m.counters.count("dir_ok") ? m.counters.at("dir_ok") : -1, 1);
  EXPECT_EQ(m.counters.count("host_ok") ? m.counters.at("host_ok") : -1, 1);  // no hosts: ""
  EXPECT_EQ(m.counters.count("file_ok") ? m.counters.at("file_ok") : -1, 1);
}

}  // namespace

namespace {

// A node of an in-process type: what it needs comes from its owner through the type's maker
// (the DDS link and dfg replay register theirs so), with an output named at run time.
class Owned final : public dfg::Node {
 public:
  Owned(std::shared_ptr<std::vector<std::string>> seen, std::string port)
      : seen_(std::move(seen)), port_(std::move(port)) {}
  void start(dfg::Context& ctx) override {
    seen_->push_back("start");
    dfg::msg::Scalar s;
    s.value = 7;
    ctx.publish_untyped(port_, dfg::msg::Scalar::kTypeName,
                        std::make_shared<const dfg::msg::Scalar>(s));
    ctx.finish();
  }
  void process(dfg::Context&) override {}

 private:
  std::shared_ptr<std::vector<std::string>> seen_;
  std::string port_;
};

dfg::Contract owned_contract(const std::string& port) {
  dfg::Contract c;
  c.doc("a source whose output is named at run time").source();
  c.output<dfg::msg::Scalar>(port);
  return c;
}

dfg::NodeMaker owned_maker(std::shared_ptr<std::vector<std::string>> seen, std::string port) {
  return [seen, port](const dfg::Params&, const dfg::NodeEnv&) -> std::unique_ptr<dfg::Node> {
    return std::make_unique<Owned>(seen, port);
  };
}

}  // namespace

TEST(NodeEnv, InProcessTypesCarryTheirOwnersStateWithoutAGlobalRegistry) {
  dfg::Catalog c = dfg::Catalog::from_search_path();  // the demo printer
  auto seen = std::make_shared<std::vector<std::string>>();
  ASSERT_TRUE(
      c.add_in_process("owned", owned_contract("value_7"), owned_maker(seen, "value_7"), "test"));
  auto g = dfg::load_graph_text(
      "graph: t\nclock: deterministic\nnodes:\n  o: {type: owned}\n"
      "  p: {type: printer, inputs: {in: o/value_7}}\n",
      "g.yaml", c);
  dfg::Executor ex(g, c);
  auto r = ex.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(*seen, std::vector<std::string>{"start"});
  std::int64_t printed = -1;
  for (const auto& m : r.metrics)
    if (m.id == "p") printed = m.inputs.at(0).received;
  EXPECT_EQ(printed, 1) << "the untyped publish reached the typed input";

  // Registered again (another owner): replaced; NodeRunner makes it with the new maker.
  auto again = std::make_shared<std::vector<std::string>>();
  ASSERT_TRUE(
      c.add_in_process("owned", owned_contract("other"), owned_maker(again, "other"), "test"));
  auto runner = dfg::testing::NodeRunner::create(c, "owned", {});
  runner.start();
  EXPECT_EQ(again->size(), 1u);
  EXPECT_EQ(seen->size(), 1u);
  EXPECT_EQ(runner.outputs<dfg::msg::Scalar>("other").size(), 1u);

  // A plugin's type is not shadowed; an inconsistent contract is refused; both say why.
  EXPECT_FALSE(c.add_in_process("printer", owned_contract("x"), owned_maker(seen, "x"), "test"));
  EXPECT_NE(c.failures().back().reason.find("already provided by"), std::string::npos);
  dfg::Contract twice = owned_contract("x");
  twice.output<dfg::msg::Scalar>("x");
  EXPECT_FALSE(c.add_in_process("twice", twice, owned_maker(seen, "x"), "test"));
  EXPECT_NE(c.failures().back().reason.find("cannot be registered"), std::string::npos);
  EXPECT_FALSE(c.find("twice"));
}
