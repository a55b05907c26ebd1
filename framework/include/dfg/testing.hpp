#pragma once
// Node test harness: one node, no executor, no threads, no DDS, a manual clock.
//
//   auto r = dfg::testing::NodeRunner::of<Doubler>({{"factor", 3.0}});
//   r.start();
//   dfg::msg::Scalar s; s.stamp = 10; s.value = 2;
//   r.push("in", s);
//   r.step();
//   EXPECT_EQ(r.outputs<dfg::msg::Scalar>("out").at(0)->value, 6.0);
//
// Parameters are checked against the contract exactly as a graph file's are; inputs are queued
// and grouped with the same queue and sync policies the executor uses; timers fire as the
// manual clock is advanced; service calls the node makes are answered by the test.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/node.hpp"
#include "dfg/plugin.hpp"

namespace dfg::testing {

/// The plugin file libdfg_<folder>.so of a node folder, looked up on the plugin search path
/// (DFG_PLUGIN_PATH first, as ctest sets it); "" when it is not built.
std::string plugin_file(const std::string& folder);

class NodeRunner {
 public:
  /// Constructs node type N (linked into the test) with `params` over its declared defaults.
  /// Throws dfg::ValueError when a parameter is unknown, of the wrong type or out of range.
  /// `env`: what the node's constructor sees of where it runs (graph folder, host; the logger
  /// is always the runner's own, named `id`).
  template <class N>
  static NodeRunner of(Value::Map params = {}, std::string id = "under_test",
                       const NodeEnv& env = NodeEnv()) {
    return NodeRunner(NodeTypeEntry{"(test)", &N::declare, &::dfg::detail::construct_node<N>},
                      std::move(params), std::move(id), env);
  }
  /// Constructs a node type found in a catalog (i.e. through its plugin).
  static NodeRunner create(const Catalog& catalog, const std::string& type, Value::Map params = {},
                           std::string id = "under_test", const NodeEnv& env = NodeEnv());

  NodeRunner(NodeRunner&&) noexcept;
  NodeRunner& operator=(NodeRunner&&) noexcept;
  ~NodeRunner();

  /// Calls the node's start(). Called implicitly by the first push/step/advance.
  void start();
  /// Calls the node's stop().
  void stop();

  /// Queues a message on an input port (its stamp is the message's own).
  template <class T>
  void push(std::string_view port, T msg) {
    push_erased(port, type_name<T>(), std::make_shared<const T>(std::move(msg)));
  }
  template <class T>
  void push(std::string_view port, std::shared_ptr<const T> msg) {
    push_erased(port, type_name<T>(), std::move(msg));
  }

  /// Gives input `port` a deadline, as `deadline: S` on its edge in a graph file does
  /// (Context::input_late); counted from start() and from each push.
  void set_deadline(std::string_view port, Nanos deadline);

  /// Runs every callback that is due now (queued inputs, timers due); returns how many ran.
  std::size_t step();
  /// Moves the manual clock to t, firing every timer due on the way, in time order. The clock
  /// never goes back: a t before now() throws std::invalid_argument (a test that computed a
  /// time wrongly fails instead of running nothing).
  void advance_to(Nanos t);
  void advance(Nanos dt) { advance_to(now() + dt); }
  Nanos now() const;

  /// Everything published on `port` so far, oldest first.
  template <class T>
  std::vector<std::shared_ptr<const T>> outputs(std::string_view port) const {
    std::vector<std::shared_ptr<const T>> out;
    for (const auto& m : outputs_erased(port, type_name<T>()))
      out.push_back(std::static_pointer_cast<const T>(m));
    return out;
  }
  /// The latest message on `port`, or nullptr.
  template <class T>
  std::shared_ptr<const T> last(std::string_view port) const {
    auto all = outputs_erased(port, type_name<T>());
    return all.empty() ? nullptr : std::static_pointer_cast<const T>(all.back());
  }
  void clear_outputs();

  /// Answers calls the node makes on client port `client`: return a reply, or std::nullopt
  /// for "no reply" (the node sees CallStatus::kTimeout). Unanswered clients see kUnavailable.
  template <class Request, class Reply>
  void answer(std::string_view client, std::function<std::optional<Reply>(const Request&)> fn) {
    answer_erased(client, type_name<Request>(), type_name<Reply>(),
                  [fn = std::move(fn)](const Message& req) -> MessagePtr {
                    auto rep = fn(static_cast<const Request&>(req));
                    if (!rep) return nullptr;
                    return std::make_shared<const Reply>(std::move(*rep));
                  });
  }
  /// Number of calls the node has made on `client`.
  std::size_t calls(std::string_view client) const;

  /// Calls a service the node serves, on its serialized context.
  template <class Reply, class Request>
  CallResult<Reply> call(std::string_view service, const Request& request) {
    auto r = call_erased(service, type_name<Request>(), std::make_shared<const Request>(request));
    CallResult<Reply> out;
    out.status = r.status;
    out.error = std::move(r.error);
    out.reply = std::static_pointer_cast<const Reply>(r.reply);
    return out;
  }

  /// A counter the node raised with Context::count, or a framework counter:
  /// "drops.<input>" (queue overflow), "unmatched.<input>" (sync), "deadline_missed_<input>",
  /// "errors" (callbacks that threw). A counter not raised yet reads 0 when the node's contract
  /// declares it (Contract::counter); any other name throws std::invalid_argument naming the
  /// counters there are, so a misspelt name fails the test instead of reading 0.
  std::int64_t counter(std::string_view name) const;
  /// Every value the node gave Context::observe under `name`, in order (empty: none yet).
  std::vector<Nanos> observed(std::string_view name) const;
  bool finished() const;
  const Contract& contract() const;
  Node& node();
  template <class N>
  N& node_as() {
    return static_cast<N&>(node());
  }

  /// When true (the default), an exception thrown by the node propagates out of step();
  /// when false it is counted in "errors" like the executor's `on_error: drop`.
  void rethrow(bool on);

 private:
  struct Impl;
  NodeRunner();
  NodeRunner(const NodeTypeEntry& entry, Value::Map params, std::string id, const NodeEnv& env);
  void init(std::string type, Contract contract, const NodeMaker& make, const Value::Map& params,
            std::string id, const NodeEnv& env);
  void push_erased(std::string_view port, std::string_view type, MessagePtr msg);
  std::vector<MessagePtr> outputs_erased(std::string_view port, std::string_view type) const;
  void answer_erased(std::string_view client, std::string_view req_type, std::string_view rep_type,
                     std::function<MessagePtr(const Message&)> fn);
  CallResult<Message> call_erased(std::string_view service, std::string_view req_type,
                                  MessagePtr request);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfg::testing
