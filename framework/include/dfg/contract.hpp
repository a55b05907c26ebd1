#pragma once
// Contract: what a node type declares about itself, statically, before any instance exists:
// typed inputs and outputs, service servers and clients, parameters (type, default, range,
// doc), input synchronization groups, counters. `dfg nodes` prints it; the graph validator checks
// every graph file against it; the executor wires ports by it.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"
#include "dfg/value.hpp"

namespace dfg {

class Node;
class Context;

/// What an input queue does when a message arrives and the queue is full.
enum class QueuePolicy {
  kDropOldest,  ///< discard the oldest queued message (counted as a drop)
  kDropNewest,  ///< discard the arriving message (counted as a drop)
  kBlock,       ///< never drop: the producer is held back until the consumer catches up
};
const char* to_string(QueuePolicy p);
std::optional<QueuePolicy> parse_queue_policy(std::string_view s);

/// How the inputs of one group are presented to process().
enum class Sync {
  kEach,        ///< every message triggers one callback on its own (default)
  kLatest,      ///< messages on the group's first input trigger; the others give their latest
  kExactStamp,  ///< one callback per stamp present on every input of the group; others dropped
};
const char* to_string(Sync s);

struct QueueSettings {
  int depth = 16;
  QueuePolicy policy = QueuePolicy::kDropOldest;
};

struct PortSpec {
  std::string name;
  std::string type;  ///< message type name
  std::string doc;
  bool optional = false;  ///< inputs only: may stay unconnected
  QueueSettings queue;    ///< inputs only: default queue, the graph file may override it

  PortSpec& make_optional() {
    optional = true;
    return *this;
  }
  PortSpec& default_queue(int depth, QueuePolicy policy = QueuePolicy::kDropOldest) {
    queue = {depth, policy};
    return *this;
  }
};

/// A request/reply service served by the node. The handler runs on the node's serialized
/// context, never concurrently with its other callbacks.
struct ServiceSpec {
  using Handler = std::function<MessagePtr(Node&, Context&, const Message&)>;
  std::string name;
  std::string request_type;
  std::string reply_type;
  std::string doc;
  Handler handler;  ///< empty for clients
};

struct ParamSpec {
  enum class Type { kBool, kInt, kDouble, kString, kIntList, kDoubleList, kStringList, kAny };
  std::string name;
  Type type = Type::kAny;
  Value default_value;
  std::string doc;
  std::optional<double> min, max;    ///< numbers and number lists: inclusive bounds
  std::vector<std::string> choices;  ///< strings: the allowed values, when not empty

  ParamSpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  ParamSpec& at_least(double lo) {
    min = lo;
    return *this;
  }
  ParamSpec& one_of(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
  }
  /// Checks v against type, range and choices; returns the error text, empty when it is fine.
  /// An integer is accepted where a double is declared.
  std::string check(const Value& v) const;
  static const char* type_name(Type t);
};

/// A counter the node raises with Context::count.
struct CounterSpec {
  std::string name;
  std::string doc;
};

struct SyncGroup {
  Sync policy = Sync::kEach;
  std::vector<std::string> inputs;
};

namespace detail {
template <class T>
struct ParamTypeOf {
  static constexpr ParamSpec::Type value = ParamSpec::Type::kAny;
};
template <>
struct ParamTypeOf<bool> {
  static constexpr auto value = ParamSpec::Type::kBool;
};
template <>
struct ParamTypeOf<int> {
  static constexpr auto value = ParamSpec::Type::kInt;
};
template <>
struct ParamTypeOf<std::int64_t> {
  static constexpr auto value = ParamSpec::Type::kInt;
};
template <>
struct ParamTypeOf<double> {
  static constexpr auto value = ParamSpec::Type::kDouble;
};
template <>
struct ParamTypeOf<std::string> {
  static constexpr auto value = ParamSpec::Type::kString;
};
template <>
struct ParamTypeOf<std::vector<int>> {
  static constexpr auto value = ParamSpec::Type::kIntList;
};
template <>
struct ParamTypeOf<std::vector<std::int64_t>> {
  static constexpr auto value = ParamSpec::Type::kIntList;
};
template <>
struct ParamTypeOf<std::vector<double>> {
  static constexpr auto value = ParamSpec::Type::kDoubleList;
};
template <>
struct ParamTypeOf<std::vector<std::string>> {
  static constexpr auto value = ParamSpec::Type::kStringList;
};
}  // namespace detail

class Contract {
 public:
  /// One line that says what the node does (shown by `dfg nodes`).
  Contract& doc(std::string text) {
    doc_ = std::move(text);
    return *this;
  }
  /// Marks the node as a source: the graph ends by itself once every source has called
  /// Context::finish() and the messages in flight are drained.
  Contract& source() {
    source_ = true;
    return *this;
  }

  template <class T>
  PortSpec& input(std::string name, std::string doc = {}) {
    inputs_.push_back(
        PortSpec{std::move(name), std::string(type_name<T>()), std::move(doc), false, {}});
    return inputs_.back();
  }
  template <class T>
  PortSpec& output(std::string name, std::string doc = {}) {
    return output_untyped(std::move(name), std::string(type_name<T>()), std::move(doc));
  }
  /// An output whose type is known only at run time, by its dfg type name (a replay's recorded
  /// channels); the node publishes on it with Context::publish_untyped.
  PortSpec& output_untyped(std::string name, std::string type, std::string doc = {}) {
    outputs_.push_back(PortSpec{std::move(name), std::move(type), std::move(doc), false, {}});
    return outputs_.back();
  }

  /// A service this node serves: `Reply N::fn(Context&, const Request&)`.
  template <class Request, class Reply, class N>
  ServiceSpec& service(std::string name, Reply (N::*fn)(Context&, const Request&),
                       std::string doc = {}) {
    ServiceSpec s{std::move(name), std::string(type_name<Request>()),
                  std::string(type_name<Reply>()), std::move(doc), nullptr};
    s.handler = [fn](Node& node, Context& ctx, const Message& req) -> MessagePtr {
      return std::make_shared<Reply>(
          (static_cast<N&>(node).*fn)(ctx, static_cast<const Request&>(req)));
    };
    services_.push_back(std::move(s));
    return services_.back();
  }

  /// A service this node calls (wired in the graph file under `clients:`).
  template <class Request, class Reply>
  ServiceSpec& client(std::string name, std::string doc = {}) {
    clients_.push_back(ServiceSpec{std::move(name), std::string(type_name<Request>()),
                                   std::string(type_name<Reply>()), std::move(doc), nullptr});
    return clients_.back();
  }

  template <class T>
  ParamSpec& param(std::string name, T default_value, std::string doc) {
    ParamSpec p;
    p.name = std::move(name);
    p.type = detail::ParamTypeOf<T>::value;
    p.default_value = Value(default_value);
    p.doc = std::move(doc);
    params_.push_back(std::move(p));
    return params_.back();
  }
  ParamSpec& param(std::string name, const char* default_value, std::string doc) {
    return param<std::string>(std::move(name), std::string(default_value), std::move(doc));
  }

  /// Declares a counter the node raises with Context::count(name): what it counts, and that
  /// it exists before it is first raised (a test reads a counter the node did not raise as 0
  /// only when it is declared: dfg::testing::NodeRunner::counter).
  Contract& counter(std::string name, std::string doc = {}) {
    counters_.push_back(CounterSpec{std::move(name), std::move(doc)});
    return *this;
  }

  /// Presents the named inputs to process() together, by the given policy.
  Contract& sync(Sync policy, std::vector<std::string> inputs) {
    sync_.push_back(SyncGroup{policy, std::move(inputs)});
    return *this;
  }

  const std::string& doc() const { return doc_; }
  bool is_source() const { return source_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ServiceSpec>& services() const { return services_; }
  const std::vector<ServiceSpec>& clients() const { return clients_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  const std::vector<SyncGroup>& sync_groups() const { return sync_; }
  const std::vector<CounterSpec>& counters() const { return counters_; }

  const PortSpec* find_input(std::string_view name) const;
  const PortSpec* find_output(std::string_view name) const;
  const ServiceSpec* find_service(std::string_view name) const;
  const ServiceSpec* find_client(std::string_view name) const;
  const ParamSpec* find_param(std::string_view name) const;

  /// Checks the declaration itself (duplicate names, sync groups naming unknown inputs,
  /// defaults outside their own range); returns the problems, empty when consistent.
  std::vector<std::string> self_check() const;

 private:
  std::string doc_;
  bool source_ = false;
  std::vector<PortSpec> inputs_, outputs_;
  std::vector<ServiceSpec> services_, clients_;
  std::vector<ParamSpec> params_;
  std::vector<SyncGroup> sync_;
  std::vector<CounterSpec> counters_;
};

}  // namespace dfg
