#include "dfg_view/output_view.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dfg_map_io/octree_bytes.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::view {

namespace {

// Messages carry no run-time type (dfg::Message is not polymorphic): a view is made for the
// type its output declares, and the executor only publishes that type on it.
template <class T>
const T& as(const Message& m) {
  return static_cast<const T&>(m);
}

/// An 8-bit BGR or gray copy of the image that JPEG can take (depth: 0-10 m as 0-255).
cv::Mat to_8bit(const msg::Image& img) {
  if (!img.consistent())
    throw std::runtime_error("image " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + " does not fit its data");
  auto* data = const_cast<std::uint8_t*>(img.data.data());  // wrapped read-only, copied below
  const auto step = static_cast<std::size_t>(img.step);
  switch (img.encoding) {
    case msg::Image::Encoding::kGray8:
      return cv::Mat(img.height, img.width, CV_8UC1, data, step).clone();
    case msg::Image::Encoding::kBgr8:
      return cv::Mat(img.height, img.width, CV_8UC3, data, step).clone();
    case msg::Image::Encoding::kDepth32F: {
      cv::Mat out;
      cv::Mat(img.height, img.width, CV_32FC1, data, step).convertTo(out, CV_8UC1, 25.5);
      return out;
    }
  }
  throw std::runtime_error("unknown image encoding");
}

cv::Mat to_bgr(const msg::Image& img) {
  cv::Mat m = to_8bit(img);
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  return m;
}

std::vector<std::uint8_t> jpeg(const cv::Mat& m, int quality) {
  std::vector<std::uint8_t> out;
  if (!cv::imencode(".jpg", m, out, {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)}))
    throw std::runtime_error("JPEG encoding failed");
  return out;
}

class SingleChannel : public OutputView {
 protected:
  SingleChannel(std::string topic, const Schema& schema) { channels_.push_back({topic, &schema}); }
  void convert(const Message& m, const Wanted& wanted, const Emit& emit) final {
    if (wanted(0)) emit(0, one(m));
  }
  virtual std::vector<std::uint8_t> one(const Message& m) = 0;
};

// ---- images ---------------------------------------------------------------------------------

class ImageView final : public SingleChannel {
 public:
  ImageView(std::string topic, bool key, int quality)
      : SingleChannel(std::move(topic), ros2::compressed_image_schema()),
        key_(key),
        quality_(quality) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const msg::Image& img = key_ ? as<msg::KeyImage>(m).image : as<msg::Image>(m);
    return ros2::compressed_image(m.stamp, img.frame_id.empty() ? "camera" : img.frame_id, "jpeg",
                                  jpeg(to_8bit(img), quality_));
  }

 private:
  bool key_;
  int quality_;
};

const msg::Image& key_image_of(const std::shared_ptr<const msg::Features>& f) {
  if (!f || !f->key_image) throw std::runtime_error("features without their key image");
  return f->key_image->image;
}

class FeaturesView final : public SingleChannel {
 public:
  FeaturesView(std::string topic, int quality)
      : SingleChannel(std::move(topic), ros2::compressed_image_schema()), quality_(quality) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const auto& f = as<msg::Features>(m);
    if (!f.key_image) throw std::runtime_error("features without their key image");
    cv::Mat img = to_bgr(f.key_image->image);
    for (const auto& k : f.keypoints)
      cv::circle(img, cv::Point2f(k.x, k.y), 2, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    return ros2::compressed_image(m.stamp, "camera", "jpeg", jpeg(img, quality_));
  }

 private:
  int quality_;
};

/// The later key image, each match a line from its keypoint in the earlier image to the later.
class MatchesView final : public SingleChannel {
 public:
  MatchesView(std::string topic, bool relative, int quality)
      : SingleChannel(std::move(topic), ros2::compressed_image_schema()),
        relative_(relative),
        quality_(quality) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const msg::Matches* matches = nullptr;
    const std::vector<std::uint8_t>* inliers = nullptr;
    if (relative_) {
      const auto& r = as<msg::RelativePose>(m);
      if (!r.matches) throw std::runtime_error("relative pose without its matches");
      matches = r.matches.get();
      inliers = &r.inlier_mask;
    } else {
      matches = &as<msg::Matches>(m);
    }
    if (!matches->first || !matches->second) throw std::runtime_error("matches without features");
    cv::Mat img = to_bgr(key_image_of(matches->second));
    const auto& a = matches->first->keypoints;
    const auto& b = matches->second->keypoints;
    for (std::size_t k = 0; k < matches->matches.size(); ++k) {
      const auto& mm = matches->matches[k];
      if (mm.first < 0 || mm.second < 0 || static_cast<std::size_t>(mm.first) >= a.size() ||
          static_cast<std::size_t>(mm.second) >= b.size())
        continue;  // an index outside the features: nothing to draw
      const bool in = !inliers || (k < inliers->size() && (*inliers)[k] != 0);
      const cv::Scalar colour = in ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 230);
      const cv::Point2f p(a[static_cast<std::size_t>(mm.first)].x,
                          a[static_cast<std::size_t>(mm.first)].y);
      const cv::Point2f q(b[static_cast<std::size_t>(mm.second)].x,
                          b[static_cast<std::size_t>(mm.second)].y);
      cv::line(img, p, q, colour, 1, cv::LINE_AA);
      cv::circle(img, q, 2, colour, 1, cv::LINE_AA);
    }
    return ros2::compressed_image(m.stamp, "camera", "jpeg", jpeg(img, quality_));
  }

 private:
  bool relative_;
  int quality_;
};

// ---- clouds and the map ---------------------------------------------------------------------

const std::vector<std::string>& xyz() {
  static const std::vector<std::string> n{"x", "y", "z"};
  return n;
}

class CloudView final : public SingleChannel {
 public:
  CloudView(std::string topic, bool mesh, std::string world)
      : SingleChannel(std::move(topic), ros2::point_cloud2_schema()),
        mesh_(mesh),
        world_(std::move(world)) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    static_assert(sizeof(msg::Point3f) == 12, "Point3f is three packed floats");
    const std::vector<msg::Point3f>& p =
        mesh_ ? as<msg::Mesh>(m).vertices : as<msg::PointCloud>(m).points;
    const std::string& frame = mesh_ ? world_ : as<msg::PointCloud>(m).frame_id;
    if (!mesh_) {
      // The depth filter's range sigma as a fourth field: Foxglove and Lichtblick colour a
      // cloud by any of its fields, so the user sees which points are sure.
      const auto& sig = as<msg::PointCloud>(m).range_sigmas;
      if (!sig.empty() && sig.size() == p.size()) {
        static const std::vector<std::string> names{"x", "y", "z", "range_sigma"};
        std::vector<float> v;
        v.reserve(4 * p.size());
        for (std::size_t i = 0; i < p.size(); ++i)
          v.insert(v.end(), {p[i].x, p[i].y, p[i].z, sig[i]});
        return ros2::point_cloud2(m.stamp, frame.empty() ? world_ : frame, names, v.data(),
                                  p.size());
      }
    }
    return ros2::point_cloud2(m.stamp, frame.empty() ? world_ : frame, xyz(),
                              p.empty() ? nullptr : &p[0].x, p.size());
  }

 private:
  bool mesh_;
  std::string world_;
};

/// The occupied cells' centres; a pruned leaf larger than a cell becomes its cells.
class MapView final : public SingleChannel {
 public:
  MapView(std::string topic, std::size_t max_points, std::string world)
      : SingleChannel(std::move(topic), ros2::point_cloud2_schema()),
        max_points_(max_points),
        world_(std::move(world)) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const auto& map = as<msg::OccupancyMap>(m);
    std::vector<float> v;
    if (!map.data.empty()) {
      auto tree = map_io::tree_from_bytes(map.data);  // throws BadTreeBytes, a runtime_error
      const double res = tree->getResolution();
      for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
        if (!tree->isNodeOccupied(*it)) continue;
        const double size = it.getSize();
        const int n = std::max(1, static_cast<int>(std::lround(size / res)));
        const double x0 = it.getX() - size / 2 + res / 2, y0 = it.getY() - size / 2 + res / 2,
                     z0 = it.getZ() - size / 2 + res / 2;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
              if (v.size() / 3 >= max_points_) goto full;
              v.push_back(static_cast<float>(x0 + i * res));
              v.push_back(static_cast<float>(y0 + j * res));
              v.push_back(static_cast<float>(z0 + k * res));
            }
      }
    }
  full:
    return ros2::point_cloud2(m.stamp, map.frame_id.empty() ? world_ : map.frame_id, xyz(),
                              v.data(), v.size() / 3);
  }

 private:
  std::size_t max_points_;
  std::string world_;
};

// ---- poses ----------------------------------------------------------------------------------

class PoseView final : public OutputView {
 public:
  PoseView(const std::string& node, const std::string& port, const ViewOptions& o)
      : child_(node + "/" + port), o_(o) {
    const std::string topic = "/" + node + "/" + port;
    channels_ = {{topic, &ros2::pose_stamped_schema()},
                 {"/tf", &ros2::tf_message_schema()},
                 {topic + "/path", &ros2::path_schema()}};
  }
  void convert(const Message& m, const Wanted& wanted, const Emit& emit) override {
    const auto& p = as<msg::Pose>(m);
    const std::string& frame = p.frame_id.empty() ? o_.world_frame : p.frame_id;
    if (wanted(0)) emit(0, ros2::pose_stamped(m.stamp, frame, p.T));
    if (wanted(1)) emit(1, ros2::tf_message(m.stamp, frame, child_, p.T));
    // The path is kept whether or not it is watched, so that a client that subscribes late
    // sees the whole flight.
    const auto& t = p.T.t;
    if (path_.empty() || std::hypot(t.x - last_.x, t.y - last_.y, t.z - last_.z) >= o_.path_step) {
      path_.push_back({m.stamp, p.T});
      last_ = t;
      if (path_.size() > o_.path_max_poses) path_.erase(path_.begin());
    }
    if (wanted(2) && (sent_ < 0 || m.stamp - sent_ >= o_.path_period || m.stamp < sent_)) {
      sent_ = m.stamp;
      emit(2, ros2::path(m.stamp, frame, path_));
    }
  }

 private:
  std::string child_;
  ViewOptions o_;
  std::vector<ros2::StampedPose> path_;
  msg::Vec3 last_;
  Nanos sent_ = -1;
};

// ---- the collision check -------------------------------------------------------------------

msg::Vec3 cross(const msg::Vec3& a, const msg::Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// A rotation whose columns are the given axes (x, y, z).
msg::Transform axes(const msg::Vec3& x, const msg::Vec3& y, const msg::Vec3& z) {
  msg::Transform T;
  T.R = {x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z};
  return T;
}

/// The checked volume (a box for the rectangle, a cylinder for the corridor; red when something
/// occupied was in it, green when not) and the nearest hit as a sphere.
class CheckView final : public SingleChannel {
 public:
  CheckView(std::string topic, std::string ns, std::string world)
      : SingleChannel(std::move(topic), ros2::marker_array_schema()),
        ns_(std::move(ns)),
        world_(std::move(world)) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const auto& q = as<msg::MapQueryResult>(m);
    const auto& v = q.volume;
    ros2::Marker vol, hit;
    vol.ns = hit.ns = ns_;
    vol.id = 0;
    hit.id = 1;
    if (!(v.length > 0)) {
      vol.action = hit.action = ros2::Marker::kDelete;
      return ros2::marker_array(m.stamp, world_, {vol, hit});
    }
    const msg::Vec3 d = v.direction, w = v.width_axis;
    vol.position = {v.origin.x + d.x * v.length / 2, v.origin.y + d.y * v.length / 2,
                    v.origin.z + d.z * v.length / 2};
    if (v.corridor) {
      vol.type = ros2::Marker::kCylinder;  // its axis is the marker's z
      vol.orientation = axes(w, cross(d, w), d);
      vol.scale = {2 * v.radius, 2 * v.radius, v.length};
    } else {
      vol.orientation = axes(d, w, cross(d, w));
      vol.scale = {v.length, v.width, v.height};
    }
    const bool blocked = v.corridor ? q.occupied > 0 : q.hits > 0;
    vol.r = blocked ? 1.f : 0.2f;
    vol.g = blocked ? 0.2f : 1.f;
    vol.b = 0.2f;
    vol.a = blocked ? 0.35f : 0.2f;
    const double at = v.corridor ? q.nearest_distance : q.median_distance;
    if (blocked && at > 0) {
      hit.type = ros2::Marker::kSphere;
      hit.position = {v.origin.x + d.x * at, v.origin.y + d.y * at, v.origin.z + d.z * at};
      hit.scale = {0.15, 0.15, 0.15};
      hit.r = 1.f;
      hit.g = 0.1f;
      hit.b = 0.1f;
      hit.a = 0.9f;
    } else {
      hit.action = ros2::Marker::kDelete;
    }
    return ros2::marker_array(m.stamp, world_, {vol, hit});
  }

 private:
  std::string ns_;
  std::string world_;
};

// ---- numbers and words ----------------------------------------------------------------------

class StateView final : public SingleChannel {
 public:
  StateView(std::string topic, std::string name)
      : SingleChannel(std::move(topic), ros2::log_schema()), name_(std::move(name)) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    const auto& s = as<msg::ControllerState>(m);
    using L = msg::ControllerState::Level;
    const auto level = s.level == L::kAlert     ? ros2::LogLevel::kError
                       : s.level == L::kWarning ? ros2::LogLevel::kWarn
                                                : ros2::LogLevel::kInfo;
    return ros2::log(m.stamp, level, name_, s.reason.empty() ? s.state : s.state + ": " + s.reason);
  }

 private:
  std::string name_;
};

class TwistView final : public SingleChannel {
 public:
  explicit TwistView(std::string topic) : SingleChannel(std::move(topic), ros2::twist_schema()) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    return ros2::twist(as<msg::VelocityCommand>(m));
  }
};

class ScalarView final : public SingleChannel {
 public:
  explicit ScalarView(std::string topic)
      : SingleChannel(std::move(topic), ros2::float64_schema()) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    return ros2::float64(as<msg::Scalar>(m).value);
  }
};

class TruthView final : public SingleChannel {
 public:
  explicit TruthView(std::string topic)
      : SingleChannel(std::move(topic), ros2::ground_truth_schema()) {}
  std::vector<std::uint8_t> one(const Message& m) override {
    return ros2::ground_truth(as<msg::GroundTruthState>(m));
  }
};

}  // namespace

std::unique_ptr<OutputView> make_output_view(std::string_view type, const std::string& node,
                                             const std::string& port, const ViewOptions& o) {
  const std::string topic = "/" + node + "/" + port;
  if (type == msg::Image::kTypeName)
    return std::make_unique<ImageView>(topic, false, o.jpeg_quality);
  if (type == msg::KeyImage::kTypeName)
    return std::make_unique<ImageView>(topic, true, o.jpeg_quality);
  if (type == msg::Features::kTypeName)
    return std::make_unique<FeaturesView>(topic, o.jpeg_quality);
  if (type == msg::Matches::kTypeName)
    return std::make_unique<MatchesView>(topic, false, o.jpeg_quality);
  if (type == msg::RelativePose::kTypeName)
    return std::make_unique<MatchesView>(topic, true, o.jpeg_quality);
  if (type == msg::PointCloud::kTypeName)
    return std::make_unique<CloudView>(topic, false, o.world_frame);
  if (type == msg::Mesh::kTypeName) return std::make_unique<CloudView>(topic, true, o.world_frame);
  if (type == msg::OccupancyMap::kTypeName)
    return std::make_unique<MapView>(topic, o.map_max_points, o.world_frame);
  if (type == msg::Pose::kTypeName) return std::make_unique<PoseView>(node, port, o);
  if (type == msg::ControllerState::kTypeName) return std::make_unique<StateView>(topic, node);
  if (type == msg::VelocityCommand::kTypeName) return std::make_unique<TwistView>(topic);
  if (type == msg::Scalar::kTypeName) return std::make_unique<ScalarView>(topic);
  if (type == msg::GroundTruthState::kTypeName) return std::make_unique<TruthView>(topic);
  if (type == msg::MapQueryResult::kTypeName)
    return std::make_unique<CheckView>(topic, node + "/" + port, o.world_frame);
  return nullptr;
}

}  // namespace dfg::view
