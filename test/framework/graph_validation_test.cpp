// Every validation error a graph file can have: the message, the file, line and column.
#include <gtest/gtest.h>

#include <fstream>

#include "dfg/graph.hpp"
#include "test_nodes.hpp"

using dfg::Diagnostic;
using dfg::GraphError;

namespace {

const dfg::Catalog& catalog() {
  static const dfg::Catalog c = dfg::test::test_catalog();
  return c;
}

std::vector<Diagnostic> errors_of(const std::string& text,
                                  const std::vector<std::string>& set = {}) {
  try {
    dfg::LoadOptions o;
    o.overrides = set;
    dfg::load_graph_text(text, "g.yaml", catalog(), o);
  } catch (const GraphError& e) {
    return e.diagnostics();
  }
  return {};
}

// Asserts that one diagnostic has this position and contains `text`.
void expect_error(const std::vector<Diagnostic>& d, int line, int col, const std::string& text) {
  for (const auto& x : d)
    if (x.where.line == line && x.where.column == col && x.message.find(text) != std::string::npos)
      return;
  std::string all;
  for (const auto& x : d) all += "\n  " + x.str();
  ADD_FAILURE() << "no error at " << line << ":" << col << " containing \"" << text
                << "\"; got:" << all;
}

}  // namespace

TEST(GraphValidation, ValidGraphLoads) {
  auto g = dfg::load_graph(std::string(DFG_SOURCE_DIR) + "/graphs/examples/demo.yaml", catalog());
  EXPECT_EQ(g.nodes.size(), 7u);
  EXPECT_EQ(g.edges.size(), 6u);
  ASSERT_EQ(g.clients.size(), 1u);
  EXPECT_EQ(g.clients[0].server_node, "total");
  const auto* slow = g.find("slow");
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->params.get<double>("cost_ms"), 2.0);
  for (const auto& e : g.edges)
    if (e.to_node == "slow") {
      EXPECT_EQ(e.queue.depth, 8);
      EXPECT_EQ(e.queue.policy, dfg::QueuePolicy::kDropOldest);
    }
}

TEST(GraphValidation, YamlSyntaxError) {
  auto d = errors_of("graph: t\nnodes:\n  a: {type: counter\n  b: 1\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where.file, "g.yaml");
  EXPECT_EQ(d[0].where.line, 4);
  EXPECT_NE(d[0].message.find("YAML syntax error"), std::string::npos) << d[0].str();
}

TEST(GraphValidation, UnknownTopLevelAndNodeKeys) {
  auto d =
      errors_of("graph: t\nclok: wall\nnodes:\n  c:\n    type: counter\n    parms: {count: 1}\n");
  expect_error(d, 2, 1, "unknown key 'clok' at the top level (expected one of: graph,");
  expect_error(d, 6, 5,
               "unknown key 'parms' in 'nodes.c' (expected one of: type, include, host, params");
}

TEST(GraphValidation, UnknownNodeTypeSuggestsNearest) {
  auto d = errors_of("graph: t\nnodes:\n  c:\n    type: countr\n");
  ASSERT_EQ(d.size(), 1u);
  expect_error(d, 4, 11, "node 'c': unknown node type 'countr' (nearest known: counter");
}

TEST(GraphValidation, UnknownPorts) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  s:\n    type: scale\n    inputs: {inn: c/out}\n"
      "  p:\n    type: printer\n    inputs: {in: c/outt}\n");
  expect_error(d, 6, 19, "node 's' (scale) has no input 'inn'; its inputs are: in");
  expect_error(d, 9, 18, "node 'c' (counter) has no output 'outt'; its outputs are: out");
  // the misspelt input is the one missing: no second error that 'in' is not connected
  EXPECT_EQ(d.size(), 2u) << d.front().str();
  for (const auto& x : d) EXPECT_EQ(x.message.find("not connected"), std::string::npos) << x.str();
}

TEST(GraphValidation, TypeMismatchNamesBothEndsAndTypes) {
  auto d = errors_of(
      "graph: t\nnodes:\n  blobs: {type: blob_source}\n  p:\n    type: printer\n    inputs:\n      "
      "in: blobs/out\n");
  ASSERT_EQ(d.size(), 1u);
  expect_error(
      d, 7, 11,
      "input 'in' of node 'p' (printer) takes dfg.msg.Scalar, but 'blobs/out' emits dfg.test.Blob");
}

TEST(GraphValidation, RequiredInputUnconnected) {
  auto d = errors_of("graph: t\nnodes:\n  p:\n    type: printer\n");
  expect_error(d, 3, 3, "input 'in' (dfg.msg.Scalar) of node 'p' (printer) is not connected");
}

TEST(GraphValidation, OptionalInputMayStayUnconnected) {
  EXPECT_TRUE(errors_of("graph: t\nnodes:\n  o: {type: order_probe}\n").empty());
}

TEST(GraphValidation, TwoProducersOnOneInput) {
  // a YAML map cannot hold one key twice without yaml-cpp keeping both: the loader catches it
  auto d = errors_of(
      "graph: t\nnodes:\n  a: {type: counter}\n  b: {type: counter}\n  p:\n    type: printer\n"
      "    inputs:\n      in: a/out\n      in: b/out\n");
  expect_error(d, 9, 7, "input 'in' of node 'p' is wired twice (one producer per input)");
}

TEST(GraphValidation, ParameterErrors) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c:\n    type: counter\n    params: {count: 2.5, rate_hz: -1, colour: "
      "red}\n");
  expect_error(d, 5, 21, "parameter 'count' of node 'c' (counter, int) expects an int, got 2.5");
  expect_error(d, 5, 35,
               "parameter 'rate_hz' of node 'c' (counter, double) value -1 is out of range [0.001, "
               "10000000]");
  expect_error(d, 5, 47,
               "unknown parameter 'colour' for node 'c' (counter); its parameters are: count, "
               "rate_hz, start, step");
  auto s = errors_of(
      "graph: t\nnodes:\n  s:\n    type: slow\n    inputs: {in: c/out}\n    params: {mode: nap}\n  "
      "c: {type: counter}\n");
  expect_error(
      s, 6, 20,
      "parameter 'mode' of node 's' (slow, string) value 'nap' is not one of: sleep, spin");
}

TEST(GraphValidation, DuplicateNodeId) {
  auto d = errors_of("graph: t\nnodes:\n  c: {type: counter}\n  c: {type: counter}\n");
  expect_error(d, 4, 3, "duplicate node id 'c'");
}

// Found by fuzz/graph_loader_fuzzer.cpp: a node id given twice, first as a scalar, passed the
// schema (which saw the second, a map) and the loader's n["host"] on the first threw
// YAML::BadSubscript instead of a GraphError. Any key given twice is now an error.
TEST(GraphValidation, FuzzAKeyGivenTwiceIsAnErrorNotAnException) {
  std::vector<Diagnostic> d;
  EXPECT_NO_THROW(d = errors_of("graph: t\nnodes:\n  c: oops\n  c: {type: counter}\n"));
  expect_error(d, 4, 3, "duplicate node id 'c'");
  d = errors_of("graph: t\nnodes:\n  c: {type: counter}\nnodes: 3\n");
  expect_error(d, 4, 1, "key 'nodes' is given twice at the top level");
  d = errors_of("graph: t\nnodes:\n  c:\n    type: counter\n    type: [printer]\n");
  expect_error(d, 5, 5, "key 'type' is given twice in 'nodes.c'");
  d = errors_of("graph: t\nnodes:\n  c:\n    type: counter\n    params: {count: 2, count: x}\n");
  expect_error(d, 5, 24, "parameter 'count' of node 'c' is given twice");
}

// Numbers the schema passed must be read the same way by the loader: a queue depth written with
// form feeds before it ("\f\f4", a plain scalar to YAML) passed the schema as the integer 4 and
// then threw YAML::TypedBadConversion out of the loader (found by the fuzz stage in CI).
TEST(GraphValidation, FuzzNumbersWithLeadingWhiteSpaceAreNotNumbers) {
  std::vector<Diagnostic> d;
  EXPECT_NO_THROW(d = errors_of("graph: t\nnodes:\n  c: {type: counter}\n  p:\n    type: printer\n"
                                "    inputs: {in: {from: c/out, queue: \f\f4}}\n"));
  ASSERT_FALSE(d.empty()) << "a queue of '\\f\\f4' was accepted";
  EXPECT_NE(d.front().message.find("queue"), std::string::npos) << d.front().message;
  // a number the schema accepts is read as such everywhere (also past yaml-cpp's own parsing)
  EXPECT_NO_THROW(
      d = errors_of(
          "graph: t\nduration: 1e1\nnodes:\n  c: {type: counter, latency: .5, watchdog: +2}\n"
          "  p:\n    type: printer\n    inputs: {in: {from: c/out, queue: +4, deadline: 1E-1}}\n"));
  EXPECT_TRUE(d.empty()) << d.front().str();
}

TEST(GraphValidation, ClientMustBeWiredToAServiceOfTheRightTypes) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  m:\n    type: monitor\n    clients: {total: "
      "c/out}\n");
  expect_error(d, 6, 22,
               "client 'total' of node 'm' is wired to 'c/out', which is not a service ('out' is "
               "an output, not a service)");
  auto e = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  m:\n    type: monitor\n    clients: {totl: "
      "c/x}\n");
  expect_error(e, 6, 21, "node 'm' (monitor) has no client port 'totl'; its clients are: total");
  auto f = errors_of("graph: t\nnodes:\n  a:\n    type: accumulator\n    inputs: {in: a/total}\n");
  expect_error(f, 5, 18,
               "node 'a' (accumulator) has no output 'total'; its outputs are: (none) ('total' is "
               "a service: wire it under clients:)");
}

TEST(GraphValidation, UnknownNodeInReference) {
  auto d = errors_of(
      "graph: t\nnodes:\n  counter: {type: counter}\n  p:\n    type: printer\n    inputs: {in: "
      "countr/out}\n");
  expect_error(
      d, 6, 18,
      "'countr/out' names node 'countr', which is not in the graph (did you mean 'counter'?)");
  EXPECT_EQ(d.size(), 1u) << "the input is wired (wrongly), not unconnected: " << d.back().str();
}

TEST(GraphValidation, QueuePolicyAndNodeShape) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  p:\n    type: printer\n    inputs:\n      in: "
      "{from: c/out, policy: sometimes}\n");
  expect_error(d, 7, 33,
               "'nodes.p.inputs.in.policy': 'sometimes' is not an allowed value (drop_oldest, "
               "drop_newest, block)");
  auto e = errors_of("graph: t\nnodes:\n  c: {params: {}}\n");
  expect_error(e, 3, 6,
               "a node has exactly one of 'type' (a node type) or 'include' (a subgraph file)");
  auto f = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  p: {type: printer, inputs: {in: c-out}}\n");
  expect_error(f, 4, 35, "expected a port reference 'node/port'");
}

TEST(GraphValidation, MissingInclude) {
  auto d = errors_of("graph: t\nnodes:\n  sub:\n    include: does_not_exist.yaml\n");
  expect_error(d, 4, 14, "cannot read included graph 'does_not_exist.yaml'");
}

TEST(GraphValidation, SubgraphsWithTheirOwnParameters) {
  auto g = dfg::load_graph(std::string(DFG_TEST_GRAPHS) + "/with_subgraph.yaml", catalog());
  const auto* inner = g.find("twice.scale");
  ASSERT_TRUE(inner) << "subgraph nodes are named <include id>.<node id>";
  EXPECT_EQ(inner->params.get<double>("factor"), 3.0);  // ${factor}, given by the include
  bool wired_in = false, wired_out = false;
  for (const auto& e : g.edges) {
    if (e.from_node == "counter" && e.to_node == "twice.scale") wired_in = true;
    if (e.from_node == "twice.scale" && e.to_node == "print") wired_out = true;
  }
  EXPECT_TRUE(wired_in && wired_out);
  try {
    dfg::load_graph(std::string(DFG_TEST_GRAPHS) + "/with_bad_subgraph.yaml", catalog());
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    const auto& d = e.diagnostics()[0];
    EXPECT_NE(d.where.file.find("bad_scale_stage.yaml"), std::string::npos)
        << d.str();  // the included file's line
    EXPECT_NE(d.message.find("unknown node type 'scal'"), std::string::npos) << d.str();
  }
}

// A subgraph's parameter may name the subgraph one of its include nodes takes (a pipeline
// with a parameter for the stage its variants swap): nodes and wiring as with a fixed name.
TEST(GraphValidation, SubgraphChosenByAParameter) {
  const std::string dir = DFG_TEST_GRAPHS;
  auto with = [](const std::string& stage) {
    return "graph: t\nnodes:\n  c: {type: counter, params: {count: 3}}\n  sub:\n"
           "    include: chosen_stage.yaml\n    params: {stage: " +
           stage +
           ", factor: 4.0}\n    inputs: {in: c/out}\n  p:\n    type: printer\n"
           "    inputs: {in: sub/out}\n";
  };
  auto g = dfg::load_graph_text(with("scale_stage.yaml"), dir + "/t.yaml", catalog());
  const auto* first = g.find("sub.first");
  const auto* inner = g.find("sub.inner.scale");
  ASSERT_TRUE(first && inner) << "the chosen subgraph's nodes are named <include id>.<node id>";
  EXPECT_EQ(first->params.get<double>("factor"), 4.0);
  EXPECT_EQ(inner->params.get<double>("factor"), 2.0);  // scale_stage.yaml's own default
  std::vector<std::string> order;
  for (const auto& n : g.nodes) order.push_back(n.id);
  EXPECT_EQ(order, (std::vector<std::string>{"c", "sub.first", "sub.inner.scale", "p"}))
      << "an included subgraph's nodes take the include node's place";
  int wired = 0;
  for (const auto& e : g.edges) {
    if (e.from_node == "c" && e.to_node == "sub.first") ++wired;
    if (e.from_node == "sub.first" && e.to_node == "sub.inner.scale") ++wired;
    if (e.from_node == "sub.inner.scale" && e.to_node == "p") ++wired;
  }
  EXPECT_EQ(wired, 3);
  // A chosen file that is not there: the error names the file chosen, at the include line.
  try {
    dfg::load_graph_text(with("no_such_stage.yaml"), dir + "/t.yaml", catalog());
    FAIL() << "a missing chosen subgraph was accepted";
  } catch (const GraphError& e) {
    bool named = false;
    std::string all;
    for (const auto& d : e.diagnostics()) {
      all += "\n  " + d.str();
      named |=
          d.where.file.find("chosen_stage.yaml") != std::string::npos && d.where.line == 13 &&
          d.message.find("cannot read included graph 'no_such_stage.yaml'") != std::string::npos;
    }
    EXPECT_TRUE(named) << all;
  }
}

TEST(GraphValidation, CommandLineOverrides) {
  const std::string text = "graph: t\nnodes:\n  c: {type: counter, params: {count: 5}}\n";
  auto g = dfg::load_graph_text(text, "g.yaml", catalog(), {{"c.count=7", "c.rate_hz=2.5"}});
  EXPECT_EQ(g.find("c")->params.get<int>("count"), 7);
  EXPECT_EQ(g.find("c")->params.get<double>("rate_hz"), 2.5);
  auto d = errors_of(text, {"c.count=many"});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where.file, "<command line>");
  EXPECT_NE(d[0].message.find("expects an int, got string many"), std::string::npos) << d[0].str();
  auto e = errors_of(text, {"x.count=1"});
  EXPECT_NE(e.at(0).message.find("no node 'x'"), std::string::npos);
}

TEST(GraphValidation, HostsMustBeDeclared) {
  auto d = errors_of(
      "graph: t\nhosts: {drone: {}, ground: {}}\nnodes:\n  c: {type: counter, host: air}\n  p: "
      "{type: printer, inputs: {in: c/out}}\n");
  expect_error(
      d, 4, 28,
      "node 'c' names host 'air', which the graph does not declare (hosts: drone, ground)");
  expect_error(d, 5, 3, "node 'p' has no 'host:' but the graph declares hosts (drone, ground)");
}

TEST(GraphValidation, HostWithoutAHostsSection) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter, host: drone}\n  p: {type: printer, inputs: {in: "
      "c/out}}\n");
  ASSERT_EQ(d.size(), 1u) << d.front().str();
  expect_error(d, 3, 28,
               "node 'c' names host 'drone', but the graph declares no hosts (add a top-level "
               "'hosts:' map, e.g. hosts: {drone: {}}, or drop the node's 'host:')");
}

TEST(GraphValidation, BadIndentationIsNamed) {
  // deeper than the line above, which has its value: YAML reads it as more of that value
  auto d = errors_of("graph: t\nnodes:\n  c:\n    type: counter\n      params: {count: 3}\n");
  ASSERT_EQ(d.size(), 1u);
  expect_error(d, 5, 7,
               "YAML syntax error: illegal map value: bad indentation: line 5 is indented deeper "
               "(6 spaces) than line 4 above it (4), which has its value already");
  auto top = errors_of("graph: t\n  nodes:\n  c: {type: counter}\n");
  expect_error(top, 2, 3, "bad indentation: line 2 is indented deeper (2 spaces) than line 1");
  // between two levels
  auto e = errors_of("graph: t\nnodes:\n  c:\n    type: counter\n   params: {count: 3}\n");
  ASSERT_EQ(e.size(), 1u);
  expect_error(e, 5, 4,
               "YAML syntax error: end of map not found: bad indentation: line 5 is indented by 3 "
               "spaces, but the keys it could belong with are at 4 (line 4), 2 (line 3), 0 (line "
               "2)");
  // not an indentation slip: yaml-cpp's own words, where it said them
  auto f = errors_of("graph: t\nnodes:\n  c: {type: counter}\n  p: type: printer\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].message.find("indentation"), std::string::npos) << f[0].str();
}

TEST(GraphValidation, NodeIdCharactersPointAtTheId) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter}\n  my-printer: {type: printer, inputs: {in: "
      "c/out}}\n  2nd: {type: counter}\n");
  ASSERT_EQ(d.size(), 2u) << d.front().str();
  expect_error(d, 4, 3,
               "node id 'my-printer' may contain only letters, digits and '_' and must not start "
               "with a digit (e.g. 'my_printer')");
  expect_error(d, 5, 3, "node id '2nd' may contain only letters");
  for (const auto& x : d) EXPECT_EQ(x.message.find("property name"), std::string::npos) << x.str();
  auto h = errors_of("graph: t\nhosts: {drone.1: {}}\nnodes:\n  c: {type: counter, host: a}\n");
  expect_error(h, 2, 9, "host name 'drone.1' may contain only letters, digits and '_'");
}

TEST(GraphValidation, QueueDepthIsAnIntegerInRange) {
  const std::string head = "graph: t\nnodes:\n  c: {type: counter}\n  p:\n    type: printer\n";
  for (const std::string q : {"99999999999999999999", "1000001", "0", "2.5", "many"}) {
    auto d = errors_of(head + "    inputs: {in: {from: c/out, queue: " + q + "}}\n");
    ASSERT_EQ(d.size(), 1u) << q << ": " << d.front().str();
    expect_error(
        d, 6, 39,
        "'nodes.p.inputs.in.queue': queue must be an integer from 1 to 1000000, got '" + q + "'");
  }
  EXPECT_TRUE(errors_of(head + "    inputs: {in: {from: c/out, queue: 1000000}}\n").empty());
}

TEST(GraphValidation, ReplacedNodesNeedNoInputsOrValidParameters) {
  const std::string text =
      "graph: t\nnodes:\n  s: {type: scale, params: {factor: x}}\n  p: {type: printer, inputs: "
      "{in: s/out}}\n";
  auto d = errors_of(text);
  expect_error(d, 3, 3, "input 'in' (dfg.msg.Scalar) of node 's' (scale) is not connected");
  dfg::LoadOptions o;
  o.replaced = {"s"};
  auto g = dfg::load_graph_text(text, "g.yaml", catalog(), o);
  ASSERT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].from_node, "s");
  EXPECT_EQ(g.edges[0].type, "dfg.msg.Scalar");
  // the other nodes are checked as usual
  o.replaced = {"p"};
  EXPECT_THROW(dfg::load_graph_text(text, "g.yaml", catalog(), o), GraphError);
}

TEST(GraphValidation, UnknownTypeNamesTheFoldersSearched) {
  dfg::Catalog c;
  c.load_folder("/nonexistent/plugins");
  c.load_folder(DFG_TEST_PLUGIN_DIR);
  try {
    dfg::load_graph_text("graph: t\nnodes:\n  x: {type: offset}\n", "g.yaml", c);
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    const auto& m = e.diagnostics()[0].message;
    EXPECT_NE(
        m.find("plugin folders searched: /nonexistent/plugins, " +
               std::string(DFG_TEST_PLUGIN_DIR) + " (more with DFG_PLUGIN_PATH=dir[:dir...])"),
        std::string::npos)
        << m;
  }
}

TEST(GraphValidation, ReportsEveryErrorSortedByLine) {
  auto d = errors_of(
      "graph: t\nnodes:\n  c: {type: counter, params: {count: x}}\n  p: {type: printr}\n  s: "
      "{type: scale, inputs: {in: c/nope}}\n");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_LT(d[0].where.line, d[1].where.line);
  EXPECT_LT(d[1].where.line, d[2].where.line);
}

// `dfg run --host ground` needs the plugins of the ground's nodes only: the other hosts' nodes
// are named, not looked up, and an edge that crosses takes its type from this host's end.
TEST(GraphValidation, AHostChecksItsOwnNodesAndItsEndOfEachCrossingEdge) {
  const std::string text =
      "graph: t\nhosts: {drone: {}, ground: {}}\nnodes:\n"
      "  c: {type: counter, host: drone}\n"
      "  alarm: {type: obstacle_alarm, host: drone, params: {range: x}, inputs: {in: c/out}}\n"
      "  p: {type: printer, host: ground, inputs: {in: alarm/alarm}}\n"
      "  m: {type: monitor, host: ground, clients: {total: acc/total}}\n"
      "  acc: {type: accumulator, host: drone, inputs: {in: c/out}}\n";
  // The whole graph (dfg check, dfg launch): every node's type is needed.
  expect_error(errors_of(text), 5, 17, "unknown node type 'obstacle_alarm'");
  dfg::LoadOptions o;
  o.host = "ground";
  auto g = dfg::load_graph_text(text, "g.yaml", catalog(), o);
  EXPECT_EQ(g.nodes.size(), 5u);
  const auto* alarm = g.find("alarm");
  ASSERT_TRUE(alarm);
  EXPECT_EQ(alarm->params.value("range").as_string(), "x") << "as written, unchecked";
  int crossing = 0, remote = 0;
  for (const auto& e : g.edges) {
    if (e.to_node == "p") {
      ++crossing;
      EXPECT_EQ(e.type, "dfg.msg.Scalar") << "the type of the printer's input, on this host";
    } else {
      ++remote;
      EXPECT_EQ(e.type, "") << e.from_node << " -> " << e.to_node << ": both ends elsewhere";
    }
  }
  EXPECT_EQ(crossing, 1);
  EXPECT_EQ(remote, 2);
  ASSERT_EQ(g.clients.size(), 1u);
  EXPECT_EQ(g.clients[0].request_type, "dfg.msg.Scalar") << "from the monitor's client port";
  EXPECT_EQ(g.clients[0].reply_type, "dfg.msg.Scalar");
  // The drone runs obstacle_alarm: there its type must be known.
  o.host = "drone";
  try {
    dfg::load_graph_text(text, "g.yaml", catalog(), o);
    ADD_FAILURE() << "the drone loaded a node type it does not have";
  } catch (const GraphError& e) {
    expect_error(e.diagnostics(), 5, 17, "unknown node type 'obstacle_alarm'");
  }
  // This host's end of a crossing edge and of a crossing client is still checked.
  o.host = "ground";
  std::string wrong = text;
  wrong.replace(wrong.find("{in: alarm/alarm}"), 17, "{inn: alarm/alarm}");
  wrong.replace(wrong.find("{total: acc/total}"), 18, "{totl: acc/total}");
  try {
    dfg::load_graph_text(wrong, "g.yaml", catalog(), o);
    ADD_FAILURE() << "a wrong input name on this host's end was accepted";
  } catch (const GraphError& e) {
    expect_error(e.diagnostics(), 6, 50,
                 "node 'p' (printer) has no input 'inn'; its inputs are: in");
    expect_error(e.diagnostics(), 7, 52, "node 'm' (monitor) has no client port 'totl'");
  }
}

TEST(GraphValidation, ExposedOutputsAreCheckedAndNamedThroughSubgraphs) {
  const std::string dir = DFG_TEST_GRAPHS;
  const std::string text =
      "graph: t\nexpose: [c/out, twice/out, c/out]\nnodes:\n"
      "  c: {type: counter, params: {count: 3}}\n"
      "  twice:\n    include: scale_stage.yaml\n    inputs: {in: c/out}\n"
      "  p: {type: printer, inputs: {in: twice/out}}\n";
  dfg::LoadOptions o;
  o.expose = {"p/nothing_here", "c/out"};
  try {
    dfg::load_graph_text(text, dir + "/t.yaml", catalog(), o);
    ADD_FAILURE() << "an exposed output that does not exist was accepted";
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.diagnostics()[0].str();
    EXPECT_EQ(e.diagnostics()[0].str(),
              "<command line>: --expose 'p/nothing_here': node 'p' (printer) has no output "
              "'nothing_here'; its outputs are: (none)");
  }
  o.expose = {"c/out"};
  auto g = dfg::load_graph_text(text, dir + "/t.yaml", catalog(), o);
  ASSERT_EQ(g.expose.size(), 2u) << "each output once";
  EXPECT_EQ(g.expose[0].node + "/" + g.expose[0].port, "c/out");
  EXPECT_EQ(g.expose[0].type, "dfg.msg.Scalar");
  EXPECT_EQ(g.expose[0].where.line, 2);
  EXPECT_EQ(g.expose[1].node + "/" + g.expose[1].port, "twice.scale/out")
      << "a subgraph's exported output, by its include";
  auto d = errors_of("graph: t\nexpose: [c/nope, x/out]\nnodes:\n  c: {type: counter}\n");
  expect_error(d, 2, 10, "expose 'c/nope': node 'c' (counter) has no output 'nope'");
  expect_error(d, 2, 18, "'x/out' names node 'x', which is not in the graph");
  auto e = errors_of("graph: t\nexpose: c/out\nnodes:\n  c: {type: counter}\n");
  expect_error(e, 2, 9, "'expose'");
  // Under --host, another host's output on the command line cannot be published here.
  dfg::LoadOptions h;
  h.host = "ground";
  h.expose = {"c/out"};
  try {
    dfg::load_graph_text(
        "graph: t\nhosts: {drone: {}, ground: {}}\nnodes:\n  c: {type: counter, host: drone}\n"
        "  p: {type: printer, host: ground, inputs: {in: c/out}}\n",
        "g.yaml", catalog(), h);
    ADD_FAILURE() << "--expose of another host's output was accepted";
  } catch (const GraphError& ex) {
    ASSERT_EQ(ex.diagnostics().size(), 1u);
    EXPECT_NE(ex.diagnostics()[0].message.find(
                  "node 'c' runs on host 'drone', not on 'ground' (expose it in that host's "
                  "process)"),
              std::string::npos)
        << ex.diagnostics()[0].str();
  }
}
