#include "dfg/dds/codec.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>

namespace dfg::dds {

void* Arena::alloc(std::size_t bytes) {
  std::size_t n = (bytes + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
  if (n == 0) n = 1;
  blocks_.push_back(std::unique_ptr<std::max_align_t[]>(new std::max_align_t[n]));
  // memset, not value-initialization: that leaves the padding of max_align_t's long double unset
  std::memset(blocks_.back().get(), 0, n * sizeof(std::max_align_t));
  return blocks_.back().get();
}

namespace {

struct Registry {
  std::mutex mu;
  std::vector<std::unique_ptr<Codec>> codecs;
  std::map<std::string, const Codec*, std::less<>> native, ros2, wire;
};

Registry& registry() {
  static Registry r;
  return r;
}

template <class M>
const Codec* lookup(M& m, std::string_view key) {
  auto it = m.find(key);
  return it == m.end() ? nullptr : it->second;
}

}  // namespace

void register_codec(std::unique_ptr<Codec> codec) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  const std::string wire = codec->descriptor()->m_typename;
  auto& by_type = codec->ros2() ? r.ros2 : r.native;
  if (by_type.count(codec->type_name()) || r.wire.count(wire))
    throw std::logic_error("dfg_dds: two codecs for " + std::string(codec->type_name()) + " (" +
                           wire + ")");
  by_type.emplace(std::string(codec->type_name()), codec.get());
  r.wire.emplace(wire, codec.get());
  r.codecs.push_back(std::move(codec));
}

const Codec* find_codec(std::string_view dfg_type) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  return lookup(r.native, dfg_type);
}

const Codec* find_ros2_codec(std::string_view dfg_type) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  return lookup(r.ros2, dfg_type);
}

const Codec* find_codec_by_wire_type(std::string_view dds_type) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  return lookup(r.wire, dds_type);
}

std::vector<const Codec*> all_codecs() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<const Codec*> out;
  for (const auto& [_, c] : r.native) out.push_back(c);
  for (const auto& [_, c] : r.ros2) out.push_back(c);
  return out;
}

}  // namespace dfg::dds
