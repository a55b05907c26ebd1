#include <gtest/gtest.h>

#include "dfg/contract.hpp"
#include "dfg/value.hpp"

using dfg::ParamSpec;
using dfg::Value;

TEST(Value, ConvertsNumbersAndRejectsOtherKinds) {
  EXPECT_EQ(Value(3).as<double>(), 3.0);
  EXPECT_EQ(Value(4.0).as<int>(), 4);
  EXPECT_THROW(Value(4.5).as<int>(), dfg::ValueError);
  EXPECT_THROW(Value("x").as<double>(), dfg::ValueError);
  EXPECT_EQ((Value(Value::List{1, 2.5}).as<std::vector<double>>()), (std::vector<double>{1, 2.5}));
}

TEST(Value, PrintsFlowYaml) {
  Value::Map m{{"a", 1}, {"b", Value::List{"x", "y z"}}, {"c", 0.5}, {"d", true}};
  EXPECT_EQ(Value(m).to_string(), "{a: 1, b: [x, \"y z\"], c: 0.5, d: true}");
}

TEST(ParamSpec, ChecksTypeRangeAndChoices) {
  ParamSpec p;
  p.type = ParamSpec::Type::kDouble;
  p.range(0, 1);
  EXPECT_EQ(p.check(Value(0.5)), "");
  EXPECT_EQ(p.check(Value(1)), "");  // an int is a fine double
  EXPECT_NE(p.check(Value(1.5)).find("out of range [0, 1]"), std::string::npos);
  EXPECT_NE(p.check(Value("a")).find("expects a number"), std::string::npos);
  ParamSpec s;
  s.type = ParamSpec::Type::kString;
  s.one_of({"sim", "dataset"});
  EXPECT_EQ(s.check(Value("sim")), "");
  EXPECT_NE(s.check(Value("real")).find("not one of: sim, dataset"), std::string::npos);
  ParamSpec l;
  l.type = ParamSpec::Type::kIntList;
  EXPECT_EQ(l.check(Value(Value::List{1, 2})), "");
  EXPECT_NE(l.check(Value(Value::List{1, 2.5})).find("element 1"), std::string::npos);
}
