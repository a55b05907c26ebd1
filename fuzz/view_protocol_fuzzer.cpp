// Fuzzes what a live-view client sends (libs/view: the Foxglove WebSocket protocol's text
// messages, parsed by dfg::view::ws::parse_client_text before the server acts on them): any
// bytes, and JSON made of the protocol's own words (fuzz/view_protocol.dict).
//
// Contract: a request whose every entry is in range, or a ProtocolError saying why, never a
// crash, another exception or a sanitizer report; the error text serializes as a status message.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "dfg_view/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto r = dfg::view::ws::parse_client_text(text);
    if (r.subscriptions.size() > dfg::view::ws::kMaxRequestEntries ||
        r.unsubscribe.size() > dfg::view::ws::kMaxRequestEntries)
      std::abort();
  } catch (const dfg::view::ws::ProtocolError& e) {
    // What the server would send back must serialize, whatever the client's bytes were.
    if (dfg::view::ws::status(2, e.what()).empty()) std::abort();
  }
  return 0;
}
