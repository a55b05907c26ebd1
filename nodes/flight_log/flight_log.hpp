#pragma once
// flight_log: the flight's record for evaluation. Writes one CSV row per message it receives
// (true and estimated camera pose, clearance and collisions, commands, controller states, map
// sizes and ages, collision-check replies) and sums the flight up at stop(): collisions,
// smallest clearance, distance flown, position error.
//
// CSV columns stamp_s,kind,x,y,z,a,b,c,text; per kind:
//   truth, estimate  x, y, z = camera centre in W (m)
//   clearance        x = nearest distance (m), y = 1 while in contact; text = nearest obstacle
//   cmd              x, y, z = vx, vy, vz (m/s), a = yaw rate (rad/s), b = 1 for hover
//   state            x = hit rate, y = level (0 info, 1 warning, 2 alert); text = state: reason
//   map              stamp = arrival; x = age on arrival (s), y = occupied cells, z = free cells,
//                    a = serialized bytes, b = clouds since start or reset
//   check            stamp = the query's; x = map age (s; nan for an empty map), y = hit rate,
//                    z = 1 for an empty map, a = rays, b = hits, c = unknown rate
#include <cstdio>
#include <optional>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"

namespace dfg::flight_log {

class FlightLog final : public Node {
 public:
  static void declare(Contract& c);
  explicit FlightLog(const Params& p);
  ~FlightLog() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

  struct Summary {
    double duration_s = 0;
    int collisions = 0;             ///< contacts (a contact lasting several messages counts once)
    std::string first_collision;    ///< obstacle name
    double first_collision_s = -1;  ///< time of the first contact since the first message
    double min_clearance = 1e9;     ///< m, body surface to the nearest obstacle
    double path_length = 0;         ///< m, along the true camera centres
    msg::Vec3 final_position;       ///< true camera centre in W at the end
    double rms_position_error =
        0;  ///< m, estimate vs truth at the estimate's stamps (nearest truth)
    int estimates = 0;
  };
  const Summary& summary() const { return s_; }

 private:
  void row(Nanos stamp, const char* kind, const std::string& fields);
  std::string path_;
  std::FILE* file_ = nullptr;
  Summary s_;
  Nanos t0_ = -1, last_ = 0;
  bool in_contact_ = false;
  std::optional<msg::Vec3> last_truth_;
  double sq_error_ = 0;
};

}  // namespace dfg::flight_log
