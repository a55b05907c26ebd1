#pragma once
// YAML -> dfg::Value, keeping YAML's own scalar typing: plain scalars that read as bool, int
// or float become those; quoted scalars stay strings.
#include <yaml-cpp/yaml.h>

#include "dfg/value.hpp"

namespace dfg::detail {

Value yaml_to_value(const YAML::Node& node);

}  // namespace dfg::detail
