#include "yaml_value.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>

namespace dfg::detail {

static Value scalar_to_value(const YAML::Node& node) {
  const std::string& s = node.Scalar();
  if (node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str") return Value(s);  // quoted
  if (s == "true" || s == "True" || s == "TRUE") return Value(true);
  if (s == "false" || s == "False" || s == "FALSE") return Value(false);
  if (s == "null" || s == "~" || s.empty()) return Value();
  // integers (decimal, optional sign); then floats (YAML 1.2 core schema incl. .inf/.nan)
  // (strtoll/strtod skip leading white space such as a form feed, which YAML keeps in a plain
  // scalar: a number starts with a digit, a sign or a point; found by the graph loader fuzzer)
  const bool numeric_start =
      std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' || s[0] == '+' || s[0] == '.';
  if (numeric_start) {
    char* end = nullptr;
    errno = 0;
    long long i = std::strtoll(s.c_str(), &end, 10);
    if (end && *end == '\0' && errno == 0 && s.find_first_of(".eE") == std::string::npos)
      return Value(static_cast<std::int64_t>(i));
  }
  if (s == ".inf" || s == "+.inf") return Value(std::numeric_limits<double>::infinity());
  if (s == "-.inf") return Value(-std::numeric_limits<double>::infinity());
  if (s == ".nan" || s == ".NaN") return Value(std::numeric_limits<double>::quiet_NaN());
  {
    char* end = nullptr;
    double d = std::strtod(s.c_str(), &end);
    if (numeric_start && end && *end == '\0') return Value(d);
  }
  return Value(s);
}

Value yaml_to_value(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return Value();
    case YAML::NodeType::Scalar:
      return scalar_to_value(node);
    case YAML::NodeType::Sequence: {
      Value::List list;
      for (const auto& e : node) list.push_back(yaml_to_value(e));
      return Value(std::move(list));
    }
    case YAML::NodeType::Map: {
      Value::Map map;
      for (const auto& kv : node) map[kv.first.Scalar()] = yaml_to_value(kv.second);
      return Value(std::move(map));
    }
  }
  return Value();
}

}  // namespace dfg::detail
