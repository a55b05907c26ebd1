#pragma once
// Messages as CDR bytes exactly as they travel over DDS: the type's dfg::dds::Codec fills the
// idlc-generated C sample, Cyclone's own stream serializer (dds_stream_write, XCDR1, the
// host's byte order) writes it, behind the 4-byte encapsulation header (00 01 00 00 for
// little endian), padded to a multiple of 4 as Cyclone pads.
#include <cstdint>
#include <string>
#include <vector>

#include "dfg/dds/codec.hpp"
#include "dfg/message.hpp"

namespace dfg::record {

/// Appends the CDR encoding of `m` (with encapsulation header) to `out`.
void to_cdr(const dds::Codec& codec, const Message& m, std::vector<std::uint8_t>& out);

/// Decodes CDR bytes (with encapsulation header, either byte order). Throws dds::DecodeError
/// ("malformed" for bytes that are not a valid sample of the type, or the codec's reasons).
MessagePtr from_cdr(const dds::Codec& codec, const std::uint8_t* data, std::size_t size);

/// The OMG IDL text (the schemas/ files, #includes resolved, preprocessor lines removed) that
/// defines the wire type of `codec`, for an MCAP schema with encoding "omgidl".
std::string idl_schema(const dds::Codec& codec);

}  // namespace dfg::record
