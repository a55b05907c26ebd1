#include "flow_matcher.hpp"

#include <spdlog/logger.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace dfg::flow_matcher {
namespace {

/// A grey copy of the key image (the tracker keeps it as the next pair's first image).
bool to_gray(const msg::Image& im, cv::Mat& gray) {
  if (!im.consistent() || im.width <= 0 || im.height <= 0) return false;
  if (im.encoding != msg::Image::Encoding::kGray8 && im.encoding != msg::Image::Encoding::kBgr8)
    return false;
  const cv::Mat wrapped(
      im.height, im.width, im.encoding == msg::Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1,
      const_cast<std::uint8_t*>(im.data.data()), static_cast<std::size_t>(im.step));
  if (im.encoding == msg::Image::Encoding::kBgr8)
    cv::cvtColor(wrapped, gray, cv::COLOR_BGR2GRAY);
  else
    wrapped.copyTo(gray);
  return true;
}

/// Where corners may be: not on the black border undistortion leaves, nor next to it (its
/// edge is a strong corner that does not move with the scene).
cv::Mat inside_mask(const cv::Mat& gray, int margin) {
  cv::Mat zero;
  cv::compare(gray, 0, zero, cv::CMP_EQ);
  if (cv::countNonZero(zero) == 0) return {};
  const int k = 2 * std::max(1, margin) + 1;
  cv::dilate(zero, zero, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  cv::Mat mask;
  cv::bitwise_not(zero, mask);
  return mask;
}

msg::Keypoint keypoint(const cv::Point2f& p, float size) {
  msg::Keypoint k;
  k.x = p.x;
  k.y = p.y;
  k.size = size;
  return k;
}

}  // namespace

Tracks track(const cv::Mat& first, const cv::Mat& second, const FlowSettings& s) {
  Tracks t;
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(first, corners, s.max_corners, s.quality_level, s.min_distance_px,
                          inside_mask(first, s.border_margin_px), s.block_size);
  t.corners = static_cast<int>(corners.size());
  if (corners.empty()) return t;
  const cv::Size win(s.window_px, s.window_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  std::vector<cv::Point2f> forward, back;
  std::vector<std::uint8_t> ok_f, ok_b;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(first, second, corners, forward, ok_f, err, win, s.max_level, stop);
  cv::calcOpticalFlowPyrLK(second, first, forward, back, ok_b, err, win, s.max_level, stop);
  const cv::Rect2f inside(0, 0, static_cast<float>(second.cols - 1),
                          static_cast<float>(second.rows - 1));
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!ok_f[i] || !ok_b[i] || !inside.contains(forward[i])) continue;
    if (second.at<std::uint8_t>(cvRound(forward[i].y), cvRound(forward[i].x)) == 0) continue;
    const float fb = static_cast<float>(cv::norm(back[i] - corners[i]));
    if (!(fb <= s.max_fb_error_px)) continue;
    t.a.push_back(keypoint(corners[i], static_cast<float>(s.block_size)));
    t.b.push_back(keypoint(forward[i], static_cast<float>(s.block_size)));
    t.fb_error.push_back(fb);
  }
  return t;
}

void FlowMatcher::declare(Contract& c) {
  c.doc(
      "Matches consecutive key images by optical-flow tracks (Shi-Tomasi corners, pyramidal "
      "Lucas-Kanade, forward-backward check) instead of descriptors; beyond the thesis");
  c.input<msg::KeyImage>("key_image", "undistorted key images, in stamp order");
  c.output<msg::Matches>("matches",
                         "tracks previous -> current (first = previous; keypoints only, match i "
                         "pairs keypoint i of both); stamp = the current key image's");
  c.param<int>("max_corners", 1000, "corners detected in the previous key image").range(1, 100000);
  c.param<double>("quality_level", 0.01, "corner threshold, relative to the strongest corner")
      .range(1e-6, 1.0);
  c.param<double>("min_distance_px", 7.0, "least distance between corners").range(0.0, 1000.0);
  c.param<int>("window_px", 21, "Lucas-Kanade window (odd)").range(3, 101);
  c.param<int>("max_level", 4, "pyramid levels above the image").range(0, 8);
  c.param<double>("max_fb_error_px", 1.0,
                  "forward-backward check: a track whose back-track misses its start by more is "
                  "dropped")
      .range(0.01, 100.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"corners", "dropped_bad_image", "dropped_out_of_order", "empty_matches",
                           "reset_size_change", "tracks"})
    c.counter(name);
}

FlowMatcher::FlowMatcher(const Params& p) {
  s_.max_corners = p.get<int>("max_corners");
  s_.quality_level = p.get<double>("quality_level");
  s_.min_distance_px = p.get<double>("min_distance_px");
  s_.window_px = p.get<int>("window_px") | 1;
  s_.max_level = p.get<int>("max_level");
  s_.max_fb_error_px = p.get<double>("max_fb_error_px");
}

void FlowMatcher::process(Context& ctx) {
  auto k = ctx.input<msg::KeyImage>("key_image");
  if (!k) return;
  cv::Mat gray;
  if (!to_gray(k->image, gray)) {
    ctx.count("dropped_bad_image");
    ctx.log().warn("key image at stamp {}: unusable image ({}x{}, step {}, {} bytes); dropped",
                   k->stamp, k->image.width, k->image.height, k->image.step, k->image.data.size());
    return;
  }
  if (previous_ && k->stamp <= previous_->stamp) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("key image at stamp {} not after the previous ({}); dropped", k->stamp,
                   previous_->stamp);
    return;
  }
  if (previous_ && gray.size() != previous_gray_.size()) {
    ctx.count("reset_size_change");
    ctx.log().warn("key image at stamp {}: size changed ({}x{} -> {}x{}); starting over from it",
                   k->stamp, previous_gray_.cols, previous_gray_.rows, gray.cols, gray.rows);
    previous_.reset();
  }
  if (!previous_) {  // the first key image: nothing to track from yet
    previous_ = k;
    previous_gray_ = std::move(gray);
    return;
  }
  Tracks t = track(previous_gray_, gray, s_);
  ctx.count("corners", t.corners);
  ctx.count("tracks", static_cast<std::int64_t>(t.a.size()));
  auto first = std::make_shared<msg::Features>();
  first->stamp = previous_->stamp;
  first->keypoints = std::move(t.a);
  first->key_image = previous_;
  auto second = std::make_shared<msg::Features>();
  second->stamp = k->stamp;
  second->keypoints = std::move(t.b);
  second->key_image = k;
  msg::Matches out;
  out.stamp = k->stamp;
  out.matches.reserve(t.fb_error.size());
  for (std::size_t i = 0; i < t.fb_error.size(); ++i)
    out.matches.push_back(
        {static_cast<std::int32_t>(i), static_cast<std::int32_t>(i), t.fb_error[i]});
  if (out.matches.empty()) {
    ctx.count("empty_matches");
    ctx.log().warn("no tracks between key images at {} and {} ({} corners)", previous_->stamp,
                   k->stamp, t.corners);
  }
  out.first = std::move(first);
  out.second = std::move(second);
  previous_ = k;
  previous_gray_ = std::move(gray);
  ctx.publish("matches", std::move(out));
}

}  // namespace dfg::flow_matcher

DFG_NODE(dfg::flow_matcher::FlowMatcher, "flow_matcher")
