#include "dfg_view/view_recording.hpp"

#include <algorithm>

namespace dfg::view {

namespace {
record::McapWriterOptions with_profile(record::McapWriterOptions o) {
  o.profile = "ros2";
  return o;
}
}  // namespace

ViewRecording::ViewRecording(const std::string& path, record::McapWriterOptions options,
                             const std::map<std::string, std::string>& metadata)
    : writer_(path, with_profile(std::move(options))) {
  writer_.add_metadata("dfg", metadata);
}

ViewRecording::~ViewRecording() {
  try {
    close();
  } catch (...) {
  }
}

std::uint32_t ViewRecording::add_channel(const ChannelSpec& channel) {
  auto it = schemas_.find(channel.schema->name);
  if (it == schemas_.end())
    it = schemas_
             .emplace(channel.schema->name,
                      writer_.add_schema(channel.schema->name, "ros2msg", channel.schema->text))
             .first;
  channels_.push_back({writer_.add_channel(it->second, channel.topic, "cdr"), 0});
  return static_cast<std::uint32_t>(channels_.size() - 1);
}

void ViewRecording::write(std::uint32_t channel, Nanos stamp, Nanos log_time,
                          std::vector<std::uint8_t> bytes) {
  if (writer_.closed() || channel >= channels_.size()) return;
  auto& c = channels_[channel];
  writer_.write(c.id, c.sequence++, static_cast<std::uint64_t>(std::max<Nanos>(log_time, 0)),
                static_cast<std::uint64_t>(std::max<Nanos>(stamp, 0)), bytes.data(), bytes.size());
}

void ViewRecording::close() { writer_.close(); }

}  // namespace dfg::view
