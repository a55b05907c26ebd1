#pragma once
// Messages of mapping and control (thesis chapter 5).
#include <cstdint>
#include <string>
#include <string_view>

#include "dfg/message.hpp"
#include "dfg_msg/geometry.hpp"

namespace dfg::msg {

/// Collision-check request (thesis 5.1): a rectangle through the drone, turned by alpha (yaw
/// offset) and beta (pitch offset) from the camera's viewing direction; rays normal to it.
struct MapQuery : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.MapQuery";
  double alpha = 0;                ///< rad, positive turns the look direction to the left
  double beta = 0;                 ///< rad, positive turns the look direction up
  double d_crit = 2.0;             ///< m
  double width = 1.0;              ///< m
  double height = 0.5;             ///< m
  bool unknown_is_unsafe = false;  ///< also count rays entering unknown space before d_crit
  /// rectangle: the thesis' rays from a width x height rectangle; corridor: every map cell in the
  /// cylinder of `radius` around the line from the drone along the direction, up to d_crit
  enum class Mode : std::uint8_t { kRectangle = 0, kCorridor = 1 };
  Mode mode = Mode::kRectangle;
  double radius = 0.35;  ///< m, corridor: the drone's body radius plus a margin
  /// m along the direction: with unknown_is_unsafe, unexplored space nearer than this is not
  /// counted (a forward camera cannot see the edges of the drone's own width close by: with a
  /// +-29.5 deg field of view, a 1 m wide rectangle's edges come into view 0.9 m ahead)
  double unknown_from = 0;
  /// corridor: the reply's block_distance is that of the min_cells-th nearest occupied cell, so
  /// that a lone cell nearer than the obstacle does not set how far the obstacle is
  std::int32_t min_cells = 1;
};

struct MapQueryResult : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.MapQueryResult";
  double hit_rate = 0;         ///< share of rays hitting an occupied cell closer than d_crit
  double median_distance = 0;  ///< m, of the hits (0 when none)
  double unknown_rate = 0;     ///< share of rays entering unknown space before d_crit
  std::int32_t rays = 0, hits = 0, unknown = 0;
  Nanos query_stamp = 0;  ///< stamp of the request
  Nanos map_stamp = 0;    ///< stamp of the newest cloud in the map (0: empty map)
  Nanos map_age = 0;      ///< query_stamp - map_stamp
  bool map_empty = true;
  // corridor mode (0 in rectangle mode): the cells in the corridor, unknown_rate = unknown of
  // them, hit_rate = occupied of them
  std::int32_t cells = 0, occupied = 0;
  double nearest_distance = 0;            ///< m along the direction to the nearest occupied cell
  double nearest_probability = 0;         ///< its occupancy probability (0: none occupied)
  std::int32_t nearest_observations = 0;  ///< hits its log-odds amounts to, at least
  double free_distance = 0;               ///< m: up to here every cell is known free
  /// m along the direction to the query's min_cells-th nearest occupied cell (0: fewer occupied)
  double block_distance = 0;

  /// The volume that was checked, in W, for display (the live view draws it): from `origin`
  /// along the unit `direction` for `length` m; the rectangle's `width` x `height` across, its
  /// width along the unit `width_axis`, or the corridor's cylinder of `radius`. `length` 0: no
  /// volume (the check stopped before it had a pose).
  struct Volume {
    Vec3 origin, direction, width_axis;
    double length = 0, width = 0, height = 0, radius = 0;
    bool corridor = false;
  };
  Volume volume;
};

/// Velocity command in the quad-rotor frame Q (x front, y left, z up), with a yaw rate.
struct VelocityCommand : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.VelocityCommand";
  double vx = 0, vy = 0, vz = 0;  ///< m/s
  double yaw_rate = 0;            ///< rad/s, positive turns left
  bool hover = false;             ///< true: stop and hold position (all velocities zero)
  enum class Action : std::uint8_t { kNone = 0, kTakeOff = 1, kLand = 2, kEmergency = 3 };
  Action action = Action::kNone;
};

/// What the controller tells the operator (assisted flight alerts, fail-safe reasons).
struct ControllerState : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.ControllerState";
  enum class Level : std::uint8_t { kInfo = 0, kWarning = 1, kAlert = 2 };
  Level level = Level::kInfo;
  std::string state;   ///< e.g. "forward", "evade_left", "hover_failsafe"
  std::string reason;  ///< human-readable
  double hit_rate = 0;
};

/// An empty trigger (e.g. "reset the map").
struct Trigger : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Trigger";
  std::string reason;
};

/// Simulator/dataset ground truth beyond the pose: collisions and clearance.
struct GroundTruthState : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.GroundTruthState";
  bool collided = false;
  std::string obstacle;         ///< name of what the drone touches ("" when none)
  double nearest_distance = 0;  ///< m, from the drone body's surface to the nearest obstacle
  std::string nearest_obstacle;
  Vec3 position_world;  ///< true camera centre in W
};

}  // namespace dfg::msg
