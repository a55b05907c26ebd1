#include "dfg/record/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>

#include "idl_files.hpp"  // generated: kIdlFiles (file name -> text)

namespace dfg::record {

namespace {
constexpr std::uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1 (ddsi/q_protocol.h)

bool little_endian() {
  const std::uint16_t one = 1;
  std::uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

struct Sample {
  void* p;
  const std::uint32_t* ops;
  bool filled = false;
  ~Sample() {
    if (filled) dds_stream_free_sample(p, ops);
    std::free(p);
  }
};
}  // namespace

void to_cdr(const dds::Codec& codec, const Message& m, std::vector<std::uint8_t>& out) {
  const dds_topic_descriptor_t* d = codec.descriptor();
  dds::Arena arena;
  void* sample = arena.alloc(d->m_size);
  codec.encode(m, sample, arena);
  dds_ostream_t os;
  dds_ostream_init(&os, 0, kXcdr1);
  dds_stream_write(&os, static_cast<const char*>(sample), d->m_ops);
  const std::size_t start = out.size();
  const std::uint8_t hdr[4] = {0x00, static_cast<std::uint8_t>(little_endian() ? 0x01 : 0x00), 0x00,
                               0x00};
  out.insert(out.end(), hdr, hdr + 4);
  out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  while ((out.size() - start) % 4 != 0) out.push_back(0);
  dds_ostream_fini(&os);
}

MessagePtr from_cdr(const dds::Codec& codec, const std::uint8_t* data, std::size_t size) {
  if (size < 4) throw dds::DecodeError("malformed", "CDR message shorter than its 4-byte header");
  if (data[0] != 0 || data[1] > 1)
    throw dds::DecodeError("malformed", "unsupported CDR encapsulation " + std::to_string(data[0]) +
                                            " " + std::to_string(data[1]) +
                                            " (expected XCDR1 plain CDR)");
  if (size - 4 > 0xFFFFFFFFu) throw dds::DecodeError("oversize", "CDR message over 4 GiB");
  const bool bswap = (data[1] == 1) != little_endian();
  const auto n = static_cast<std::uint32_t>(size - 4);
  // Every wire type has a header (or fields) before anything else: a body of zero bytes is no
  // sample (and would hand Cyclone's normalizer a null buffer).
  if (n == 0) throw dds::DecodeError("malformed", "CDR message with no body after its header");
  // normalize in place works on a copy (it byte-swaps and checks every length against n)
  std::vector<char> buf(data + 4, data + size);
  const dds_topic_descriptor_t* d = codec.descriptor();
  std::uint32_t off = 0;
  if (!dds_stream_normalize_data(buf.data(), &off, n, bswap, kXcdr1, d->m_ops))
    throw dds::DecodeError("malformed",
                           std::string("bytes are not a valid ") + d->m_typename + " sample");
  dds_istream_t is;
  dds_istream_init(&is, n, buf.data(), kXcdr1);
  Sample s{std::calloc(1, d->m_size ? d->m_size : 1), d->m_ops};
  if (!s.p) throw std::bad_alloc();
  dds_stream_read(&is, static_cast<char*>(s.p), d->m_ops);
  s.filled = true;
  dds_istream_fini(&is);
  return codec.decode(s.p);
}

namespace {

const std::string* idl_file(const std::string& name) {
  for (const auto& f : kIdlFiles)
    if (name == f.name) return &f.text;
  return nullptr;
}

void flatten(const std::string& name, std::set<std::string>& done, std::ostringstream& out) {
  if (!done.insert(name).second) return;
  const std::string* text = idl_file(name);
  if (!text) return;
  std::istringstream in(*text);
  std::string line;
  static const std::regex include(R"(^\s*#\s*include\s*[<"]([^">]+)[">])");
  std::ostringstream body;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, include)) {
      flatten(m[1].str(), done, out);
      continue;
    }
    if (line.find_first_not_of(" \t") != std::string::npos &&
        line[line.find_first_not_of(" \t")] == '#')
      continue;
    body << line << "\n";
  }
  out << body.str();
}

}  // namespace

std::string idl_schema(const dds::Codec& codec) {
  // "dfg::msg::Image" -> top module "dfg", struct "Image"
  const std::string wire = codec.descriptor()->m_typename;
  const std::string top = wire.substr(0, wire.find("::"));
  const std::string leaf = wire.substr(wire.rfind("::") + 2);
  const std::regex defines("struct\\s+" + leaf + "\\s*\\{");
  const std::regex module("module\\s+" + top + "\\b");
  for (const auto& f : kIdlFiles) {
    if (!std::regex_search(f.text, defines) || !std::regex_search(f.text, module)) continue;
    std::set<std::string> done;
    std::ostringstream out;
    flatten(f.name, done, out);
    return out.str();
  }
  return {};
}

}  // namespace dfg::record
