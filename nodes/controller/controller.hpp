#pragma once
// The reactive controller node (thesis 5.2): closes the loop from the map to the drone.
// mode "autonomous": forward flight with obstacle evasion (5.2.1, figure 5.10);
// mode "assisted": gates the operator's velocity commands with map queries (5.2.2);
// mode "look_first": autonomous flight that turns and looks before it moves (beyond the thesis).
// All fail towards hovering when the map cannot vouch for the motion.
#include <optional>
#include <string>

#include "assisted_flight.hpp"
#include "autonomous_flight.hpp"
#include "dfg/node.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/pose.hpp"
#include "look_first_flight.hpp"
#include "map_check.hpp"

namespace dfg::controller {

class Controller final : public Node {
 public:
  static void declare(Contract& c);
  explicit Controller(const Params& p);
  void start(Context& ctx) override;
  void process(Context& ctx) override;

 private:
  void on_tick(Context& ctx);
  void on_operator(Context& ctx);
  void on_pose(Context& ctx);
  void on_reset(Context& ctx);
  void emit(Context& ctx, ControlOutput out);
  void report(Context& ctx, const StateReport& s);
  std::optional<double> heading(const msg::Pose& p) const;

  bool autonomous_;
  Nanos period_;
  MapCheck map_;
  std::optional<AutonomousFlight> auto_;
  std::optional<LookFirstFlight> look_;
  std::optional<AssistedFlight> assisted_;
  std::optional<StateReport> last_state_;
  std::optional<Nanos> last_operator_stamp_, last_pose_stamp_;
  std::optional<msg::Vec3> origin_, forward_axis_, up_axis_;  ///< from the first pose
};

}  // namespace dfg::controller
