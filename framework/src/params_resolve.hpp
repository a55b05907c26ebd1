#pragma once
// Resolves the parameters of one node instance against its contract: defaults filled in,
// every given value checked (unknown name, type, range, choices). Used by the graph loader and
// the test harness so both accept and reject exactly the same values.
#include <string>
#include <vector>

#include "dfg/contract.hpp"
#include "dfg/value.hpp"

namespace dfg::detail {

struct ParamProblem {
  std::string name;     ///< parameter name as given
  std::string message;  ///< full sentence without location
};

/// Returns the resolved parameters; `problems` receives one entry per bad parameter.
Params resolve_params(const Contract& contract, const Value::Map& given, const std::string& node_id,
                      const std::string& type, std::vector<ParamProblem>& problems);

}  // namespace dfg::detail
