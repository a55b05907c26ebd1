// Fuzzes every DDS codec's decode (libs/msg/dds/src/) from CDR bytes, the way a sample
// arrives from the network or from an MCAP file: dfg::record::from_cdr() checks the
// encapsulation header, normalizes the bytes with Cyclone's dds_stream_normalize_data (which
// byte-swaps and bounds-checks every length), reads the C sample and calls the codec's decode.
//
// Input: byte 0 picks the codec (index into dds::all_codecs(), modulo their number: the 17
// native message types, then the ROS 2 mirrors); the rest is the CDR message with its 4-byte
// encapsulation header. Contract: a message, or dds::DecodeError with a reason.
//
// A message that decodes must also encode again, and that encoding must decode (to the same
// message, compared by the codec's describe() text, for the native codecs): decode must not
// accept what the rest of the transport cannot carry.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dfg/dds/codec.hpp"
#include "dfg/record/cdr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<const dfg::dds::Codec*> codecs = dfg::dds::all_codecs();
  if (size < 1 || codecs.empty()) return 0;
  const dfg::dds::Codec& codec = *codecs[data[0] % codecs.size()];
  dfg::MessagePtr m;
  try {
    m = dfg::record::from_cdr(codec, data + 1, size - 1);
  } catch (const dfg::dds::DecodeError& e) {
    if (e.reason().empty()) __builtin_trap();  // the reason names a drop counter
    return 0;
  }
  if (!m) __builtin_trap();
  std::vector<std::uint8_t> again;
  dfg::record::to_cdr(codec, *m, again);
  dfg::MessagePtr back;
  try {
    back = dfg::record::from_cdr(codec, again.data(), again.size());
  } catch (const dfg::dds::DecodeError& e) {
    std::fprintf(stderr, "%s: a decoded message does not decode after encoding: %s (%s)\n",
                 std::string(codec.type_name()).c_str(), e.what(), e.reason().c_str());
    __builtin_trap();
  }
  // The ROS 2 mirrors convert (a rotation matrix to a quaternion and back, q and -q being one
  // rotation): only the native codecs carry every field as it is, so only they must describe the
  // same after the round trip.
  if (!codec.ros2() && codec.describe(*back) != codec.describe(*m)) {
    std::fprintf(stderr, "%s: the round trip changed the message:\n%s\n%s\n",
                 std::string(codec.type_name()).c_str(), codec.describe(*m).c_str(),
                 codec.describe(*back).c_str());
    __builtin_trap();
  }
  return 0;
}
