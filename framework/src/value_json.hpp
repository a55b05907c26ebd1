#pragma once
// A Value as nlohmann::json: the graph loader validates parameters with it against the schema,
// and Value::to_json() prints it (`dfg schema` writes the parameters' defaults with it).
#include <nlohmann/json.hpp>

#include "dfg/value.hpp"

namespace dfg::detail {

inline nlohmann::json to_json(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::kNull:
      return nullptr;
    case Value::Kind::kBool:
      return v.as_bool();
    case Value::Kind::kInt:
      return v.as_int();
    case Value::Kind::kDouble:
      return v.as_double();
    case Value::Kind::kString:
      return v.as_string();
    case Value::Kind::kList: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& e : v.as_list()) a.push_back(to_json(e));
      return a;
    }
    case Value::Kind::kMap: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& [k, e] : v.as_map()) o[k] = to_json(e);
      return o;
    }
  }
  return nullptr;
}

}  // namespace dfg::detail
