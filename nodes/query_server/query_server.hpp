#pragma once
#include <octomap/OcTree.h>

#include <memory>
#include <optional>

#include "check_rectangle.hpp"
#include "dfg/node.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"

namespace dfg::query_server {

/// Node "query_server": the map-query service of thesis 5.1 (collision check rectangle, hit rate
/// and median hit distance), on its own copy of the latest occupancy map.
class QueryServer final : public Node {
 public:
  static void declare(Contract& c);
  explicit QueryServer(const Params& p);
  void process(Context& ctx) override;
  msg::MapQueryResult check(Context& ctx, const msg::MapQuery& query);

  const octomap::OcTree& tree() const { return *tree_; }

 private:
  void load_map(Context& ctx, const msg::OccupancyMap& map);
  msg::MapQueryResult check_corridor_mode(Context& ctx, const msg::MapQuery& q,
                                          msg::MapQueryResult r);
  msg::MapQueryResult fail_safe(Context& ctx, msg::MapQueryResult r, const char* counter,
                                const std::string& why);

  double spacing_;
  RectangleFrame frame_;
  std::int64_t max_rays_;
  double map_l_occ_;
  bool log_odds_ = false;  // the current map came as a full tree (.ot)
  std::unique_ptr<octomap::OcTree> tree_ = std::make_unique<octomap::OcTree>(0.1);
  bool have_map_ = false;
  Nanos map_stamp_ = 0;
  msg::Vec3 voi_center_, voi_size_;
  std::optional<msg::Transform> pose_;
  bool outside_map_ = false;  // the last query's pose was outside the map's volume (log on change)
};

}  // namespace dfg::query_server
