#pragma once
// Context: everything a node may do while one of its callbacks runs. The executor, the DDS
// host process and the test harness (dfg/testing.hpp) each implement it; nodes see only this.
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "dfg/message.hpp"
#include "dfg/service.hpp"
#include "dfg/time.hpp"

namespace spdlog {
class logger;
}

namespace dfg {

class Context {
 public:
  virtual ~Context() = default;

  /// The id of this node instance in the graph (e.g. "gate").
  virtual const std::string& node_id() const = 0;

  /// The input port, timer or service name that caused this callback ("" in start/stop).
  virtual std::string_view trigger() const = 0;

  /// The current time (ns): wall clock in live runs, simulated time in deterministic runs.
  virtual Nanos now() const = 0;

  /// The message of `port` that belongs to this callback, or nullptr when the callback was
  /// not caused by that port (for Sync::kLatest: the latest message seen on the port).
  template <class T>
  std::shared_ptr<const T> input(std::string_view port) const {
    return std::static_pointer_cast<const T>(input_erased(port, type_name<T>()));
  }

  /// Publishes a new message; its sequence number is assigned here.
  template <class T>
  void publish(std::string_view port, T msg) {
    static_assert(std::is_base_of_v<Message, T>, "publish a dfg::Message");
    auto p = std::make_shared<T>(std::move(msg));
    Message& m = *p;
    publish_erased(port, type_name<T>(), std::move(p), &m);
  }
  /// Publishes a message that already exists (e.g. forwards an input); it keeps its sequence.
  template <class T>
  void publish(std::string_view port, std::shared_ptr<const T> msg) {
    publish_erased(port, type_name<T>(), std::move(msg), nullptr);
  }
  template <class T>
  void publish(std::string_view port, std::shared_ptr<T> msg) {
    Message& m = *msg;
    publish_erased(port, type_name<T>(), std::move(msg), &m);
  }

  /// Publishes a message whose type is known at run time only (a replay node's outputs are the
  /// recording's): `type` is the port's message type name (Message::kTypeName); a type that is
  /// not the port's is an error, as with publish(). The message keeps its sequence number.
  void publish_untyped(std::string_view port, std::string_view type, MessagePtr msg) {
    publish_erased(port, type, std::move(msg), nullptr);
  }

  /// Calls a service wired to the client port `client`. Blocks until the reply, the timeout,
  /// or an error. In-process the server's handler runs on the server's serialized context.
  template <class Reply, class Request>
  CallResult<Reply> call(std::string_view client, const Request& request, Nanos timeout) {
    CallResult<Message> r = call_erased(client, type_name<Request>(), type_name<Reply>(),
                                        std::make_shared<Request>(request), timeout);
    CallResult<Reply> out;
    out.status = r.status;
    out.error = std::move(r.error);
    out.reply = std::static_pointer_cast<const Reply>(r.reply);
    return out;
  }

  /// Fires process() with trigger() == name every `period` from now on (replaces a timer of
  /// the same name).
  virtual void every(std::string_view name, Nanos period) = 0;
  /// Fires process() with trigger() == name once at time `t` (or at once when t <= now()).
  virtual void at(std::string_view name, Nanos t) = 0;
  virtual void cancel(std::string_view name) = 0;

  /// A source says it has nothing more to emit: its timers stop, and the graph ends once every
  /// source has finished and the messages in flight are processed.
  virtual void finish() = 0;
  virtual bool finished() const = 0;

  /// Whether input `port` has gone longer than its edge's deadline (graph file: `deadline: S`)
  /// without a message, since the last one or since start(); false when the edge gives none.
  /// Works the same for in-process edges and edges from other hosts (arrival at this node).
  /// Each late gap is counted once as "deadline_missed_<port>". For fail-safes on a timer.
  virtual bool input_late(std::string_view port) = 0;

  /// Adds n to a named counter of this node (e.g. "dropped_nan"); printed with the metrics.
  virtual void count(std::string_view counter, std::int64_t n = 1) = 0;

  /// Adds a duration this node measured (e.g. a latency: "capture_to_command") to a named
  /// distribution of this node; its count, p50, p90, p99 and max are printed with the metrics
  /// and written by `dfg run --metrics` ("observed"). Fixed memory however long a run lasts.
  virtual void observe(std::string_view name, Nanos value) = 0;

  /// This node's logger (messages carry the node id).
  virtual spdlog::logger& log() = 0;

 protected:
  virtual MessagePtr input_erased(std::string_view port, std::string_view type) const = 0;
  /// `fresh` is non-null for a message published for the first time (its seq is assigned).
  virtual void publish_erased(std::string_view port, std::string_view type, MessagePtr msg,
                              Message* fresh) = 0;
  virtual CallResult<Message> call_erased(std::string_view client, std::string_view request_type,
                                          std::string_view reply_type, MessagePtr request,
                                          Nanos timeout) = 0;
};

}  // namespace dfg
