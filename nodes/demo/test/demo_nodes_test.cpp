// The demo nodes, tested with the node harness (dfg/testing.hpp): no executor involved.
#include <gtest/gtest.h>

#include "accumulator.hpp"
#include "adder.hpp"
#include "counter.hpp"
#include "dfg/testing.hpp"
#include "monitor.hpp"
#include "scale.hpp"
#include "slow.hpp"

using dfg::msg::Scalar;
using dfg::testing::NodeRunner;

static Scalar scalar(dfg::Nanos stamp, double v) {
  Scalar s;
  s.stamp = stamp;
  s.value = v;
  return s;
}

TEST(Counter, EmitsCountValuesAtItsRateThenFinishes) {
  auto r = NodeRunner::of<dfg::demo::Counter>({{"count", 3}, {"rate_hz", 10.0}, {"start", 5.0}});
  r.advance_to(dfg::from_seconds(1.0));
  auto out = r.outputs<Scalar>("out");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0]->stamp, dfg::from_seconds(0.1));
  EXPECT_EQ(out[2]->stamp, dfg::from_seconds(0.3));
  EXPECT_EQ(out[0]->value, 5.0);
  EXPECT_EQ(out[2]->value, 7.0);
  EXPECT_EQ(out[0]->seq, 1u);
  EXPECT_EQ(out[2]->seq, 3u);
  EXPECT_TRUE(r.finished());
}

TEST(Scale, KeepsTheStampAndMultiplies) {
  auto r = NodeRunner::of<dfg::demo::Scale>({{"factor", 3}});  // an int is fine for a double
  r.push("in", scalar(42, 2.5));
  EXPECT_EQ(r.step(), 1u);
  auto out = r.last<Scalar>("out");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->stamp, 42);
  EXPECT_EQ(out->value, 7.5);
}

TEST(Harness, RejectsBadParametersLikeTheGraphLoader) {
  EXPECT_THROW(NodeRunner::of<dfg::demo::Scale>({{"factr", 2.0}}), dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<dfg::demo::Scale>({{"factor", "two"}}), dfg::ValueError);
  try {
    NodeRunner::of<dfg::demo::Counter>({{"rate_hz", 0.0}});
    FAIL();
  } catch (const dfg::ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NodeRunner::of<dfg::demo::Slow>({{"mode", "nap"}}), dfg::ValueError);
}

TEST(Harness, QueuePolicyDropsAreCounted) {
  // slow's input queue holds 4 (drop_oldest): 6 pushes before a step drop 2
  auto r = NodeRunner::of<dfg::demo::Slow>({{"cost_ms", 0.0}});
  for (int i = 0; i < 6; ++i) r.push("in", scalar(i, i));
  EXPECT_EQ(r.step(), 4u);
  EXPECT_EQ(r.counter("drops.in"), 2);
  auto out = r.outputs<Scalar>("out");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out.front()->value, 2.0);  // the oldest two went
}

TEST(Harness, ForwardedMessageIsTheSameObject) {
  auto r = NodeRunner::of<dfg::demo::Slow>({{"cost_ms", 0.0}});
  auto msg = std::make_shared<const Scalar>(scalar(1, 1));
  r.push("in", msg);
  r.step();
  EXPECT_EQ(r.last<Scalar>("out").get(), msg.get());
}

TEST(Adder, PairsExactStampsAndDropsUnmatched) {
  auto r = NodeRunner::of<dfg::demo::Adder>();
  r.push("a", scalar(1, 1));
  r.push("a", scalar(2, 2));
  r.push("b", scalar(2, 20));  // stamp 1 on 'a' can no longer be matched
  r.push("b", scalar(3, 30));
  r.push("a", scalar(3, 3));
  EXPECT_EQ(r.step(), 2u);
  auto out = r.outputs<Scalar>("sum");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0]->value, 22.0);
  EXPECT_EQ(out[1]->value, 33.0);
  EXPECT_EQ(r.counter("unmatched.a"), 1);
}

TEST(Slow, ThrowsOnPurposeAndTheHarnessCountsIt) {
  auto r = NodeRunner::of<dfg::demo::Slow>({{"cost_ms", 0.0}, {"fail_every", 2}});
  r.rethrow(false);
  for (int i = 0; i < 4; ++i) r.push("in", scalar(i, i));
  r.step();
  EXPECT_EQ(r.counter("errors"), 2);
  EXPECT_EQ(r.outputs<Scalar>("out").size(), 2u);
}

TEST(Accumulator, ServesTheRunningTotal) {
  auto r = NodeRunner::of<dfg::demo::Accumulator>();
  r.push("in", scalar(1, 1.5));
  r.push("in", scalar(2, 2.0));
  r.step();
  auto reply = r.call<Scalar>("total", scalar(3, 10.0));
  ASSERT_TRUE(reply.ok());
  EXPECT_EQ(reply->value, 13.5);
}

TEST(Monitor, PublishesRepliesAndCountsTimeouts) {
  auto r = NodeRunner::of<dfg::demo::Monitor>({{"rate_hz", 1.0}});
  int n = 0;
  r.answer<Scalar, Scalar>("total", [&](const Scalar& q) -> std::optional<Scalar> {
    if (++n == 2) return std::nullopt;  // the second call times out
    return scalar(q.stamp, 100.0);
  });
  r.advance_to(dfg::from_seconds(3.0));
  EXPECT_EQ(r.calls("total"), 3u);
  EXPECT_EQ(r.outputs<Scalar>("reply").size(), 2u);
  EXPECT_EQ(r.counter("call_timeout"), 1);
}
