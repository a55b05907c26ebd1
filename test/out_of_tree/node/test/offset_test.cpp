// The out-of-tree node tested alone with dfg/testing.hpp, built by dfg_add_node_test().
#include <gtest/gtest.h>

#include <dfg/testing.hpp>

#include "offset.hpp"

TEST(Offset, AddsTheOffsetAndKeepsTheStamp) {
  auto r = dfg::testing::NodeRunner::of<Offset>({{"offset", 3.0}});
  dfg::msg::Scalar s;
  s.stamp = 10;
  s.value = 2;
  r.push("in", s);
  r.step();
  ASSERT_TRUE(r.last<dfg::msg::Scalar>("out"));
  EXPECT_EQ(r.last<dfg::msg::Scalar>("out")->value, 5.0);
  EXPECT_EQ(r.last<dfg::msg::Scalar>("out")->stamp, 10);
}

TEST(Offset, RefusesAnOffsetOutOfRange) {
  EXPECT_THROW(dfg::testing::NodeRunner::of<Offset>({{"offset", 1e9}}), dfg::ValueError);
}
