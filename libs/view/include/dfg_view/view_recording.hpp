#pragma once
// A recording of the view's channels (`dfg run --record F --profile view`): an MCAP file with
// profile "ros2", schemas in "ros2msg" and messages in "cdr", as rosbag2 writes them, so that
// Foxglove and Lichtblick show its camera, clouds, map and poses like the live view.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dfg/record/mcap.hpp"
#include "dfg_view/view_sink.hpp"

namespace dfg::view {

class ViewRecording final : public ViewSink {
 public:
  /// Creates `path` (throws record::McapError when it cannot). `metadata` goes into a "dfg"
  /// metadata record.
  ViewRecording(const std::string& path, record::McapWriterOptions options,
                const std::map<std::string, std::string>& metadata);
  ~ViewRecording() override;

  std::uint32_t add_channel(const ChannelSpec& channel) override;
  bool wants(std::uint32_t) const override { return true; }
  void write(std::uint32_t channel, Nanos stamp, Nanos log_time,
             std::vector<std::uint8_t> bytes) override;
  /// Finishes the file. Idempotent.
  void close();

  std::uint64_t messages() const { return writer_.messages(); }
  std::uint64_t bytes() const { return writer_.bytes_written(); }
  std::size_t channel_count() const { return channels_.size(); }

 private:
  record::McapWriter writer_;
  std::map<std::string, std::uint16_t> schemas_;
  struct Channel {
    std::uint16_t id = 0;
    std::uint32_t sequence = 0;
  };
  std::vector<Channel> channels_;
};

}  // namespace dfg::view
