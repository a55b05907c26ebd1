#pragma once
// What a node's callbacks see of the executor (dfg::Context): its inputs, outputs, timers,
// clients and counters, on the node instance's run-time state. Made for the duration of one
// callback (process, start, stop, a service handler), on the node's strand.
#include <cstdint>
#include <string>
#include <string_view>

#include "dfg/context.hpp"

namespace dfg::detail {

struct NodeRt;

class NodeContext final : public Context {
 public:
  explicit NodeContext(NodeRt& n);
  const std::string& node_id() const override;
  std::string_view trigger() const override;
  Nanos now() const override;

  void every(std::string_view name, Nanos period) override;
  void at(std::string_view name, Nanos t) override;
  void cancel(std::string_view name) override;
  void finish() override;
  bool finished() const override;
  bool input_late(std::string_view port) override;
  void count(std::string_view counter, std::int64_t k) override;
  void observe(std::string_view name, Nanos value) override;
  spdlog::logger& log() override;

 protected:
  MessagePtr input_erased(std::string_view port, std::string_view t) const override;
  void publish_erased(std::string_view port, std::string_view t, MessagePtr msg,
                      Message* fresh) override;
  CallResult<Message> call_erased(std::string_view client, std::string_view req_type,
                                  std::string_view rep_type, MessagePtr request,
                                  Nanos timeout) override;

 private:
  void set_timer(std::string_view name, Nanos t, Nanos period);
  NodeRt& n_;
};

}  // namespace dfg::detail
