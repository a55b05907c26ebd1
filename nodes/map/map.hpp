#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "local_octree.hpp"

namespace dfg::map {

/// Node "map": the probabilistic occupancy map of thesis 5.1 (OctoMap), cropped to the volume of
/// interest around the drone before each cloud is integrated.
class Map final : public Node {
 public:
  static void declare(Contract& c);
  explicit Map(const Params& p);
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

  const LocalOcTree& tree() const { return *tree_; }

 private:
  void integrate(Context& ctx, const msg::PointCloud& cloud, const msg::Pose* pose);
  void publish(Context& ctx, Nanos stamp);
  bool save(Context& ctx, const std::string& path);
  std::unique_ptr<LocalOcTree> make_tree() const;

  double resolution_, max_range_, l_occ_, l_free_, l_min_, l_max_, occupancy_threshold_;
  double max_range_sigma_;  // 0: off
  std::array<double, 3> voi_size_{};
  InsertMethod method_;
  bool publish_map_;
  bool full_tree_;  // publish .ot bytes (log-odds), not .bt
  std::string save_path_;
  std::unique_ptr<LocalOcTree> tree_;
  std::optional<msg::Vec3> last_position_;
  msg::Vec3 voi_center_;
  bool cropped_ = false;
  Nanos map_stamp_ = 0;
  std::uint64_t clouds_ = 0;
};

}  // namespace dfg::map
