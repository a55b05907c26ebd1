// dfg.msg.RelativePose <-> dfg::msg::RelativePose (schemas/dfg_vision.idl). matches travels inline
// as a sequence of 0 or 1 Matches.
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {
namespace {

class RelativePoseCodec final : public TypedCodec<msg::RelativePose, dfg_msg_RelativePose> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::RelativePose& m, dfg_msg_RelativePose& c, Arena& arena) const override {
    put_header(m, c.header);
    pose_to_c(m.first, c.first);
    pose_to_c(m.second, c.second);
    pose_to_c(m.second_prior, c.second_prior);
    c.refined = m.refined;
    c.inliers = m.inliers;
    view(c.inlier_mask, m.inlier_mask);
    if (m.matches) matches_to_c(*m.matches, *one_of(c.matches, arena), arena);
  }
  void from_c(const dfg_msg_RelativePose& c, msg::RelativePose& m) const override {
    get_header(c.header, m);
    pose_from_c(c.first, m.first);
    pose_from_c(c.second, m.second);
    pose_from_c(c.second_prior, m.second_prior);
    m.refined = c.refined;
    m.inliers = c.inliers;
    copy_out(c.inlier_mask, m.inlier_mask, "inlier_mask");
    if (c.matches._length > 1) throw DecodeError("inconsistent", "more than one Matches");
    if (c.matches._length == 1) {
      auto mm = std::make_shared<msg::Matches>();
      matches_from_c(c.matches._buffer[0], *mm);
      if (!m.inlier_mask.empty() && m.inlier_mask.size() != mm->matches.size())
        throw DecodeError("inconsistent", "inlier mask of " + std::to_string(m.inlier_mask.size()) +
                                              " for " + std::to_string(mm->matches.size()) +
                                              " matches");
      m.matches = std::move(mm);
    }
    if (m.inliers < 0) throw DecodeError("inconsistent", "negative inlier count");
  }
  std::string text(const msg::RelativePose& m) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "  %s, %d inliers, second camera at (%.3f %.3f %.3f), prior (%.3f %.3f %.3f)",
                  m.refined ? "refined" : "not refined", m.inliers, m.second.T.t.x, m.second.T.t.y,
                  m.second.T.t.z, m.second_prior.T.t.x, m.second_prior.T.t.y, m.second_prior.T.t.z);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(RelativePoseCodec, dfg_msg_RelativePose_desc, &dfg_msg_RelativePoseCall_desc,
              offsetof(dfg_msg_RelativePoseCall, body));

}  // namespace dfg::dds::codec
