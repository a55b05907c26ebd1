#include "dfg/contract.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "dfg/service.hpp"

namespace dfg {

const char* to_string(QueuePolicy p) {
  switch (p) {
    case QueuePolicy::kDropOldest:
      return "drop_oldest";
    case QueuePolicy::kDropNewest:
      return "drop_newest";
    case QueuePolicy::kBlock:
      return "block";
  }
  return "?";
}

std::optional<QueuePolicy> parse_queue_policy(std::string_view s) {
  if (s == "drop_oldest") return QueuePolicy::kDropOldest;
  if (s == "drop_newest") return QueuePolicy::kDropNewest;
  if (s == "block") return QueuePolicy::kBlock;
  return std::nullopt;
}

const char* to_string(Sync s) {
  switch (s) {
    case Sync::kEach:
      return "each";
    case Sync::kLatest:
      return "latest";
    case Sync::kExactStamp:
      return "exact_stamp";
  }
  return "?";
}

const char* to_string(CallStatus s) {
  switch (s) {
    case CallStatus::kOk:
      return "ok";
    case CallStatus::kTimeout:
      return "timeout";
    case CallStatus::kUnavailable:
      return "unavailable";
    case CallStatus::kServerError:
      return "server error";
  }
  return "?";
}

const char* ParamSpec::type_name(Type t) {
  switch (t) {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kDouble:
      return "double";
    case Type::kString:
      return "string";
    case Type::kIntList:
      return "list of int";
    case Type::kDoubleList:
      return "list of double";
    case Type::kStringList:
      return "list of string";
    case Type::kAny:
      return "any";
  }
  return "?";
}

namespace {

std::string fmt_number(double d) {
  std::ostringstream os;
  os.precision(10);
  os << d;
  return os.str();
}

std::string check_number(const ParamSpec& p, const Value& v, bool integer) {
  if (!v.is_number())
    return std::string("expects ") + (integer ? "an int" : "a number") + ", got " +
           Value::kind_name(v.kind()) + " " + v.to_string();
  if (integer && v.kind() == Value::Kind::kDouble) {
    double d = v.as_double();
    if (!std::isfinite(d) || std::floor(d) != d) return "expects an int, got " + v.to_string();
  }
  double d = v.as_double();
  if (std::isnan(d)) return "expects a number, got NaN";
  if ((p.min && d < *p.min) || (p.max && d > *p.max)) {
    std::string range = "[" + (p.min ? fmt_number(*p.min) : std::string("-inf")) + ", " +
                        (p.max ? fmt_number(*p.max) : std::string("inf")) + "]";
    return "value " + v.to_string() + " is out of range " + range;
  }
  return {};
}

std::string check_string(const ParamSpec& p, const Value& v) {
  if (v.kind() != Value::Kind::kString)
    return std::string("expects a string, got ") + Value::kind_name(v.kind()) + " " + v.to_string();
  if (!p.choices.empty()) {
    for (const auto& c : p.choices)
      if (c == v.as_string()) return {};
    std::string all;
    for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + c;
    return "value '" + v.as_string() + "' is not one of: " + all;
  }
  return {};
}

}  // namespace

std::string ParamSpec::check(const Value& v) const {
  switch (type) {
    case Type::kBool:
      if (v.kind() != Value::Kind::kBool)
        return std::string("expects a bool, got ") + Value::kind_name(v.kind()) + " " +
               v.to_string();
      return {};
    case Type::kInt:
      return check_number(*this, v, true);
    case Type::kDouble:
      return check_number(*this, v, false);
    case Type::kString:
      return check_string(*this, v);
    case Type::kIntList:
    case Type::kDoubleList:
    case Type::kStringList: {
      if (v.kind() != Value::Kind::kList)
        return std::string("expects a ") + type_name(type) + ", got " + Value::kind_name(v.kind()) +
               " " + v.to_string();
      std::size_t i = 0;
      for (const auto& e : v.as_list()) {
        std::string err = type == Type::kStringList
                              ? check_string(*this, e)
                              : check_number(*this, e, type == Type::kIntList);
        if (!err.empty()) return "element " + std::to_string(i) + " " + err;
        ++i;
      }
      return {};
    }
    case Type::kAny:
      return {};
  }
  return {};
}

template <class Spec>
static const Spec* find_named(const std::vector<Spec>& v, std::string_view name) {
  for (const auto& s : v)
    if (s.name == name) return &s;
  return nullptr;
}

const PortSpec* Contract::find_input(std::string_view n) const { return find_named(inputs_, n); }
const PortSpec* Contract::find_output(std::string_view n) const { return find_named(outputs_, n); }
const ServiceSpec* Contract::find_service(std::string_view n) const {
  return find_named(services_, n);
}
const ServiceSpec* Contract::find_client(std::string_view n) const {
  return find_named(clients_, n);
}
const ParamSpec* Contract::find_param(std::string_view n) const { return find_named(params_, n); }

std::vector<std::string> Contract::self_check() const {
  std::vector<std::string> errors;
  std::set<std::string> ports;
  auto unique = [&](const std::string& what, const std::string& name) {
    if (!ports.insert(name).second)
      errors.push_back("port name '" + name + "' declared twice (" + what + ")");
  };
  for (const auto& p : inputs_) unique("input", p.name);
  for (const auto& p : outputs_) unique("output", p.name);
  for (const auto& p : services_) unique("service", p.name);
  for (const auto& p : clients_) unique("client", p.name);
  std::set<std::string> params;
  for (const auto& p : params_) {
    if (!params.insert(p.name).second)
      errors.push_back("parameter '" + p.name + "' declared twice");
    std::string err = p.check(p.default_value);
    if (!err.empty()) errors.push_back("default of parameter '" + p.name + "' " + err);
  }
  std::set<std::string> counters;
  for (const auto& c : counters_) {
    if (c.name.empty()) errors.push_back("a counter without a name");
    if (!counters.insert(c.name).second)
      errors.push_back("counter '" + c.name + "' declared twice");
  }
  std::set<std::string> grouped;
  for (const auto& g : sync_) {
    if (g.inputs.empty()) errors.push_back("empty sync group");
    for (const auto& i : g.inputs) {
      if (!find_input(i)) errors.push_back("sync group names unknown input '" + i + "'");
      if (!grouped.insert(i).second) errors.push_back("input '" + i + "' is in two sync groups");
    }
  }
  return errors;
}

}  // namespace dfg
