#pragma once
// Where the view's messages go: the live WebSocket server or a recording. GraphView adds its
// channels before the run, asks whether each is wanted (the server: subscribed by a client; a
// recording: always) and writes the converted bytes.
#include <cstdint>
#include <vector>

#include "dfg/time.hpp"
#include "dfg_view/output_view.hpp"

namespace dfg::view {

class ViewSink {
 public:
  virtual ~ViewSink() = default;
  /// Registers a channel (before the run); returns its id.
  virtual std::uint32_t add_channel(const ChannelSpec& channel) = 0;
  /// Whether a message on `channel` would go anywhere now. Cheap; any thread.
  virtual bool wants(std::uint32_t channel) const = 0;
  /// One message; `stamp` is the message's, `log_time` the run's clock when it was published.
  virtual void write(std::uint32_t channel, Nanos stamp, Nanos log_time,
                     std::vector<std::uint8_t> bytes) = 0;
  /// The run's clock, about ten times a second while the graph runs.
  virtual void tick(Nanos /*now*/) {}
};

}  // namespace dfg::view
