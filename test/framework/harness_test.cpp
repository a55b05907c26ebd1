// The node harness (dfg/testing.hpp) fails a test that asks it something wrong, with a message,
// and reports every problem of a contract or of a node's parameters at once.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "dfg/testing.hpp"
#include "test_nodes.hpp"

using dfg::testing::NodeRunner;

namespace {

dfg::msg::Scalar scalar(dfg::Nanos stamp, double v) {
  dfg::msg::Scalar s;
  s.stamp = stamp;
  s.value = v;
  return s;
}

/// Counts NaN inputs in a declared counter; emits one tick a second.
class Declares final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<dfg::msg::Scalar>("in");
    c.counter("dropped_nan", "inputs that were NaN");
  }
  explicit Declares(const dfg::Params&) {}
  void start(dfg::Context& ctx) override { ctx.every("tick", dfg::from_seconds(1.0)); }
  void process(dfg::Context& ctx) override {
    if (ctx.trigger() == "tick") {
      ctx.count("ticks");
      return;
    }
    if (ctx.input<dfg::msg::Scalar>("in")->value != ctx.input<dfg::msg::Scalar>("in")->value)
      ctx.count("dropped_nan");
  }
};

/// Three mistakes in one declaration.
class BadContract final : public dfg::Node {
 public:
  static void declare(dfg::Contract& c) {
    c.input<dfg::msg::Scalar>("in");
    c.output<dfg::msg::Scalar>("in");
    c.param<double>("gain", 5.0, "gain").range(0, 1);
    c.counter("drops").counter("drops");
  }
  explicit BadContract(const dfg::Params&) {}
  void process(dfg::Context&) override {}
};

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

TEST(Harness, ACounterNeitherDeclaredNorRaisedFailsTheTest) {
  auto r = NodeRunner::of<Declares>();
  r.push("in", scalar(1, 2.0));
  r.step();
  EXPECT_EQ(r.counter("dropped_nan"), 0);  // declared, not raised: 0
  EXPECT_EQ(r.counter("errors"), 0);       // the harness' own
  EXPECT_EQ(r.counter("drops.in"), 0);
  EXPECT_EQ(r.counter("deadline_missed_in"), 0);
  const std::string m = what_of([&] { r.counter("droped_nan"); });
  EXPECT_NE(
      m.find("counter 'droped_nan': node 'under_test' has not raised it and does not declare it"),
      std::string::npos)
      << m;
  EXPECT_NE(m.find("declared: dropped_nan"), std::string::npos) << m;
  EXPECT_THROW(r.counter("ticks"), std::invalid_argument);  // not raised yet, not declared
  EXPECT_THROW(r.counter("drops.inn"), std::invalid_argument);
  EXPECT_THROW(r.counter("deadline_missed_x"), std::invalid_argument);
  r.advance_to(dfg::from_seconds(1.0));
  EXPECT_EQ(r.counter("ticks"), 1);  // raised: readable although not declared
  EXPECT_NE(what_of([&] { r.counter("tick"); }).find("raised so far: ticks"), std::string::npos);
}

TEST(Harness, TheClockNeverGoesBack) {
  auto r = NodeRunner::of<Declares>();
  r.advance_to(dfg::from_seconds(2.0));
  EXPECT_EQ(r.counter("ticks"), 2);
  const std::string m = what_of([&] { r.advance_to(dfg::from_seconds(1.0)); });
  EXPECT_NE(m.find("advance_to(1.000000 s): the clock is at 2.000000 s already and never goes "
                   "back"),
            std::string::npos)
      << m;
  EXPECT_THROW(r.advance(-1), std::invalid_argument);
  EXPECT_EQ(r.now(), dfg::from_seconds(2.0));
  r.advance_to(dfg::from_seconds(2.0));  // staying is fine
  r.advance(dfg::from_seconds(1.0));
  EXPECT_EQ(r.counter("ticks"), 3);
}

TEST(Harness, EveryContractProblemIsReported) {
  const std::string m = what_of([] { NodeRunner::of<BadContract>(); });
  EXPECT_NE(m.find("inconsistent contract"), std::string::npos) << m;
  EXPECT_NE(m.find("port name 'in' declared twice (output)"), std::string::npos) << m;
  EXPECT_NE(m.find("default of parameter 'gain'"), std::string::npos) << m;
  EXPECT_NE(m.find("counter 'drops' declared twice"), std::string::npos) << m;
  dfg::Catalog c;
  c.add(DFG_TYPE(BadContract, "bad_contract"), "test");
  ASSERT_EQ(c.failures().size(), 1u);
  const std::string& reason = c.failures()[0].reason;
  EXPECT_NE(reason.find("node type 'bad_contract' has an inconsistent contract (3 problems)"),
            std::string::npos)
      << reason;
  EXPECT_NE(reason.find("port name 'in' declared twice"), std::string::npos) << reason;
  EXPECT_NE(reason.find("default of parameter 'gain'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("counter 'drops' declared twice"), std::string::npos) << reason;
}

TEST(Harness, EveryParameterProblemIsReported) {
  const auto c = dfg::test::test_catalog();
  const std::string m = what_of([&] {
    NodeRunner::create(c, "counter", {{"count", 2.5}, {"rate_hz", -1.0}, {"colour", "red"}});
  });
  EXPECT_NE(m.find("parameter 'count'"), std::string::npos) << m;
  EXPECT_NE(m.find("parameter 'rate_hz'"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown parameter 'colour'"), std::string::npos) << m;
}
