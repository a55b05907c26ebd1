// dfg.msg.Matches <-> dfg::msg::Matches (schemas/dfg_vision.idl). first/second travel inline as
// sequences of 0 or 1 Features.
#include <cstddef>
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {

static_assert(sizeof(msg::Match) == sizeof(dfg_msg_Match) &&
                  offsetof(msg::Match, distance) == offsetof(dfg_msg_Match, distance),
              "Match layout differs from the IDL");

void matches_to_c(const msg::Matches& m, dfg_msg_Matches& c, Arena& arena) {
  put_header(m, c.header);
  view(c.matches, m.matches);
  if (m.first) features_to_c(*m.first, *one_of(c.first, arena), arena);
  if (m.second) features_to_c(*m.second, *one_of(c.second, arena), arena);
}

static std::shared_ptr<const msg::Features> features_of(const dds_sequence_dfg_msg_Features& s,
                                                        const char* what) {
  if (s._length > 1)
    throw DecodeError("inconsistent", std::string("more than one '") + what + "' features");
  if (s._length == 0) return nullptr;
  auto f = std::make_shared<msg::Features>();
  features_from_c(s._buffer[0], *f);
  return f;
}

void matches_from_c(const dfg_msg_Matches& c, msg::Matches& m) {
  get_header(c.header, m);
  copy_out(c.matches, m.matches, "matches");
  m.first = features_of(c.first, "first");
  m.second = features_of(c.second, "second");
  for (const auto& x : m.matches) {
    bool bad = x.first < 0 || x.second < 0 ||
               (m.first && static_cast<std::size_t>(x.first) >= m.first->keypoints.size()) ||
               (m.second && static_cast<std::size_t>(x.second) >= m.second->keypoints.size());
    if (bad)
      throw DecodeError("bad_index", "match (" + std::to_string(x.first) + ", " +
                                         std::to_string(x.second) + ") outside the keypoints");
  }
}

namespace {

class MatchesCodec final : public TypedCodec<msg::Matches, dfg_msg_Matches> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Matches& m, dfg_msg_Matches& c, Arena& a) const override {
    matches_to_c(m, c, a);
  }
  void from_c(const dfg_msg_Matches& c, msg::Matches& m) const override { matches_from_c(c, m); }
  std::string text(const msg::Matches& m) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %zu matches between %zu and %zu keypoints", m.matches.size(),
                  m.first ? m.first->keypoints.size() : 0,
                  m.second ? m.second->keypoints.size() : 0);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(MatchesCodec, dfg_msg_Matches_desc, &dfg_msg_MatchesCall_desc,
              offsetof(dfg_msg_MatchesCall, body));

}  // namespace dfg::dds::codec
