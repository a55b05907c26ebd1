#include "params_resolve.hpp"

namespace dfg::detail {

Params resolve_params(const Contract& contract, const Value::Map& given, const std::string& node_id,
                      const std::string& type, std::vector<ParamProblem>& problems) {
  Params out;
  for (const auto& spec : contract.params()) out.set(spec.name, spec.default_value);
  for (const auto& [name, value] : given) {
    const ParamSpec* spec = contract.find_param(name);
    if (!spec) {
      std::string known;
      for (const auto& p : contract.params()) known += (known.empty() ? "" : ", ") + p.name;
      problems.push_back(
          {name, "unknown parameter '" + name + "' for node '" + node_id + "' (" + type +
                     "); its parameters are: " + (known.empty() ? "(none)" : known)});
      continue;
    }
    std::string err = spec->check(value);
    if (!err.empty()) {
      problems.push_back({name, "parameter '" + name + "' of node '" + node_id + "' (" + type +
                                    ", " + ParamSpec::type_name(spec->type) + ") " + err});
      continue;
    }
    // Store numbers as the declared kind so nodes can rely on it.
    if (spec->type == ParamSpec::Type::kDouble)
      out.set(name, Value(value.as_double()));
    else if (spec->type == ParamSpec::Type::kInt)
      out.set(name, Value(value.as_int()));
    else
      out.set(name, value);
  }
  return out;
}

}  // namespace dfg::detail
