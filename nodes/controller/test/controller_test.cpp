// The controller node through the harness: scripted map-query replies drive every branch of
// the autonomous controller (thesis figure 5.10) and of the assisted controller (5.2.2), and
// the fail-safes. Expected commands follow from the parameters (speeds, distances, control
// period), expected queries from the geometry of the motion (alpha, beta).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "controller.hpp"
#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/pose.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::msg::ControllerState;
using dfg::msg::MapQuery;
using dfg::msg::MapQueryResult;
using dfg::msg::Pose;
using dfg::msg::Trigger;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using Level = ControllerState::Level;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kEps = 1e-12;
// control period 0.1 s: tick k runs at k * 0.1 s
Nanos tick(int k) { return k * from_seconds(0.1); }

/// One scripted reply of the map-query service.
struct Reply {
  double hit_rate = 0;
  bool answer = true;  ///< false: no reply (the controller sees a timeout)
  double map_age_s = 0.2;
  bool empty = false;
  double unknown_rate = 0;
  bool wrong_stamp = false;
  std::optional<double> capture_s;  ///< the newest cloud's stamp (s); unset: query - map_age
  std::optional<double> distance;   ///< median hit distance (m); unset: 1.5 when anything is hit
  // corridor mode
  int cells = 0, occupied = 0, observations = 0;
  double nearest = 0;
  std::optional<double> block;  ///< the min_cells-th nearest occupied cell (m); unset: nearest
};
Reply corridor_reply(int occupied, int observations = 0, int cells = 1300) {
  Reply r;
  r.cells = cells;
  r.occupied = occupied;
  r.observations = observations;
  r.nearest = occupied ? 1.2 : 0.0;
  r.hit_rate = cells ? static_cast<double>(occupied) / cells : 1.0;
  return r;
}
Reply free_() { return Reply{}; }
Reply blocked(double hr = 0.5) {
  Reply r;
  r.hit_rate = hr;
  return r;
}
// Blocked, the obstacle `d` m ahead (the rectangle's median hit distance).
Reply at(double d) {
  Reply r = blocked();
  r.distance = d;
  return r;
}
Reply no_reply() {
  Reply r;
  r.answer = false;
  return r;
}

/// The map-query service, answering from a script (in call order) and recording the requests.
/// When the script runs out it answers `fallback`.
struct ScriptedMap {
  std::deque<Reply> script;
  Reply fallback;
  std::vector<MapQuery> queries;

  void attach(NodeRunner& r) {
    r.answer<MapQuery, MapQueryResult>(
        "map", [this](const MapQuery& q) -> std::optional<MapQueryResult> {
          queries.push_back(q);
          Reply s = fallback;
          if (!script.empty()) {
            s = script.front();
            script.pop_front();
          }
          if (!s.answer) return std::nullopt;
          MapQueryResult m;
          m.stamp = q.stamp;
          m.query_stamp = s.wrong_stamp ? q.stamp - 1 : q.stamp;
          m.hit_rate = s.hit_rate;
          m.unknown_rate = s.unknown_rate;
          m.rays = 50;
          m.hits = static_cast<int>(std::lround(50 * s.hit_rate));
          m.median_distance = s.distance ? *s.distance : s.hit_rate > 0 ? 1.5 : 0.0;
          m.map_empty = s.empty;
          m.map_stamp = s.empty ? 0 : q.stamp - from_seconds(s.map_age_s);
          if (s.capture_s && !s.empty) m.map_stamp = from_seconds(*s.capture_s);
          m.map_age = s.empty ? q.stamp : q.stamp - m.map_stamp;
          m.cells = s.cells;
          m.occupied = s.occupied;
          m.nearest_observations = s.observations;
          m.nearest_distance = s.nearest;
          m.block_distance = s.block ? *s.block : s.nearest;
          return m;
        });
  }
  std::vector<double> alphas_deg() const {
    std::vector<double> a;
    for (const auto& q : queries) a.push_back(std::round(q.alpha / kDeg * 1e6) / 1e6);
    return a;
  }
};

VelocityCommand velocity(Nanos stamp, double vx, double vy, double vz) {
  VelocityCommand c;
  c.stamp = stamp;
  c.vx = vx;
  c.vy = vy;
  c.vz = vz;
  return c;
}

// One forward operator command per control tick (tick k gets speeds[k - 1], m/s, along x),
// each advanced to its tick.
void forward_ticks(NodeRunner& r, std::initializer_list<double> speeds) {
  int k = 1;
  for (double v : speeds) {
    r.push("operator_cmd", velocity(tick(k - 1) + 1, v, 0, 0));
    r.advance_to(tick(k));
    ++k;
  }
}

Pose pose_at(Nanos stamp, double x, double y, double z) {
  Pose p;
  p.stamp = stamp;
  p.T.t = {x, y, z};
  return p;
}

/// Autonomous runner without per-tick monitoring (the thesis' controller), unless overridden.
NodeRunner autonomous(dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"mode", "autonomous"}, {"check_during_motion", false}};
  for (auto& [k, v] : extra) p[k] = v;
  return NodeRunner::of<dfg::controller::Controller>(p);
}
NodeRunner assisted(dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"mode", "assisted"}};
  for (auto& [k, v] : extra) p[k] = v;
  return NodeRunner::of<dfg::controller::Controller>(p);
}

// With the defaults (amplitude 0.2 m, 0.5 m/s, 0.1 s ticks) the baseline motion is 16 ticks:
// 4 up, 8 down, 4 up. The first decision is at tick 17.
constexpr int kBaselineTicks = 16;
constexpr int kFirstDecision = kBaselineTicks + 1;
// forward and evade steps: 0.5 m at 0.5 m/s = 10 ticks; sidestep 0.25 m at 0.5 m/s = 5 ticks
constexpr int kStepTicks = 10;
constexpr int kSidestepTicks = 5;

const VelocityCommand& cmd_at(const std::vector<std::shared_ptr<const VelocityCommand>>& cmds,
                              int k) {
  return *cmds.at(static_cast<std::size_t>(k - 1));  // tick k is the k-th command
}

std::vector<std::string> state_names(const NodeRunner& r) {
  std::vector<std::string> s;
  for (const auto& m : r.outputs<ControllerState>("state")) s.push_back(m->state);
  return s;
}

}  // namespace

// ---------------------------------------------------------------- autonomous (figure 5.10)

TEST(Autonomous, BaselineMotionGoesUpAndDownByTheAmplitudeAndComesBack) {
  auto r = autonomous();
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(kBaselineTicks));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  ASSERT_EQ(cmds.size(), 16u);
  EXPECT_EQ(map.queries.size(), 0u) << "no query during the baseline motion";
  double z = 0, z_max = 0, z_min = 0;
  for (int k = 1; k <= 16; ++k) {
    const auto& c = cmd_at(cmds, k);
    EXPECT_EQ(c.stamp, tick(k));
    EXPECT_EQ(c.vx, 0.0);
    EXPECT_EQ(c.vy, 0.0);
    EXPECT_FALSE(c.hover);
    EXPECT_EQ(std::abs(c.vz), 0.5);
    z += c.vz * 0.1;
    z_max = std::max(z_max, z);
    z_min = std::min(z_min, z);
  }
  EXPECT_NEAR(z_max, 0.2, kEps);   // +-0.2 m (thesis 6.6)
  EXPECT_NEAR(z_min, -0.2, kEps);  // peak to peak 0.4 m > B_min 0.2 m: key images
  EXPECT_NEAR(z, 0.0, kEps);       // back at the starting altitude
  EXPECT_EQ(cmd_at(cmds, 1).vz, 0.5);
  EXPECT_EQ(cmd_at(cmds, 5).vz, -0.5);
  EXPECT_EQ(cmd_at(cmds, 13).vz, 0.5);
}

TEST(Autonomous, FreeForwardGivesAForwardStepThenTheCycleRepeats) {
  auto r = autonomous();
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  ASSERT_EQ(map.queries.size(), 1u);
  const MapQuery& q = map.queries[0];
  EXPECT_EQ(q.stamp, tick(kFirstDecision));
  EXPECT_EQ(q.alpha, 0.0);
  EXPECT_EQ(q.beta, 0.0);
  EXPECT_EQ(q.d_crit, 2.0);  // table 6.2
  EXPECT_EQ(q.width, 1.0);
  EXPECT_EQ(q.height, 0.5);
  EXPECT_FALSE(q.unknown_is_unsafe);

  r.advance_to(tick(kFirstDecision + kStepTicks));  // one tick into the next baseline
  auto cmds = r.outputs<VelocityCommand>("cmd");
  double x = 0;
  for (int k = kFirstDecision; k < kFirstDecision + kStepTicks; ++k) {
    EXPECT_EQ(cmd_at(cmds, k).vx, 0.5) << k;
    EXPECT_EQ(cmd_at(cmds, k).vy, 0.0);
    EXPECT_EQ(cmd_at(cmds, k).vz, 0.0);
    x += cmd_at(cmds, k).vx * 0.1;
  }
  EXPECT_NEAR(x, 0.5, kEps);  // forward_distance
  EXPECT_EQ(cmd_at(cmds, kFirstDecision + kStepTicks).vz, 0.5) << "baseline again after the motion";
  EXPECT_EQ(map.queries.size(), 1u);
  EXPECT_EQ(state_names(r), (std::vector<std::string>{"baseline", "forward", "baseline"}));
  auto st = r.outputs<ControllerState>("state");
  EXPECT_EQ(st[1]->stamp, tick(kFirstDecision));
  EXPECT_EQ(st[1]->level, Level::kInfo);
}

TEST(Autonomous, HitRateAtTheThresholdIsNotSafe) {
  // HR < HR_max is safe; HR == HR_max (0.1) is an obstacle
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(0.1), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45}));
  auto r2 = autonomous();
  ScriptedMap map2;
  map2.script = {blocked(0.0999)};
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map2.alphas_deg(), (std::vector<double>{0}));
  EXPECT_EQ(r2.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(Autonomous, BlockedForwardEvadesHalfLeftFirstOnATie) {
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision + kStepTicks - 1));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45}));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  double x = 0, y = 0;
  for (int k = kFirstDecision; k < kFirstDecision + kStepTicks; ++k) {
    x += cmd_at(cmds, k).vx * 0.1;
    y += cmd_at(cmds, k).vy * 0.1;
  }
  // 0.5 m along the diagonal 45 degrees to the left (Q: y left)
  EXPECT_NEAR(x, 0.5 * std::cos(45 * kDeg), kEps);
  EXPECT_NEAR(y, 0.5 * std::sin(45 * kDeg), kEps);
  EXPECT_GT(cmd_at(cmds, kFirstDecision).vy, 0.0);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "evade_left");
  EXPECT_EQ(st->hit_rate, 0.5);
}

TEST(Autonomous, CorridorCheckBlocksOnASingleOccupiedCell) {
  // check: corridor asks for the body's cylinder; one occupied cell of 1300 blocks forward (a
  // hit rate of 0.001, far under HR_max, would not have)
  auto r = autonomous({{"check", "corridor"}, {"body_radius", 0.3}, {"clearance_margin", 0.15}});
  ScriptedMap map;
  map.script = {corridor_reply(1), corridor_reply(0)};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  ASSERT_EQ(map.queries.size(), 2u);
  EXPECT_EQ(map.queries[0].mode, MapQuery::Mode::kCorridor);
  EXPECT_NEAR(map.queries[0].radius, 0.45, kEps);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "evade_left");
  EXPECT_NE(st->reason.find("free towards alpha 45 deg"), std::string::npos) << st->reason;
  // a corridor the server could not evaluate (0 cells) is not free; observations: a cell the
  // map is sure of from fewer hits than corridor_min_observations does not block, one whose
  // observations the map does not tell (0) does
  auto r2 = autonomous({{"check", "corridor"}, {"corridor_min_observations", 3}});
  ScriptedMap map2;
  map2.script = {corridor_reply(0, 0, 0), corridor_reply(2, 2), corridor_reply(1, 0),
                 corridor_reply(0)};
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  auto st2 = r2.last<ControllerState>("state");
  EXPECT_EQ(st2->state, "evade_left") << "forward not evaluated, 45 left: 2 hits < 3";
  auto r3 = autonomous({{"check", "corridor"}, {"corridor_min_observations", 3}});
  ScriptedMap map3;
  map3.script = {corridor_reply(1, 0), corridor_reply(1, 5), corridor_reply(0)};
  map3.attach(r3);
  r3.advance_to(tick(kFirstDecision));
  EXPECT_EQ(r3.last<ControllerState>("state")->state, "evade_right");
  // corridor_min_cells: fewer occupied cells than that do not block (a lone phantom), as many do
  auto r4 = autonomous({{"check", "corridor"}, {"corridor_min_cells", 3}});
  ScriptedMap map4;
  map4.script = {corridor_reply(3), corridor_reply(2)};
  map4.attach(r4);
  r4.advance_to(tick(kFirstDecision));
  EXPECT_EQ(r4.last<ControllerState>("state")->state, "evade_left") << "3 cells block, 2 do not";
}

TEST(Autonomous, FirstSideParameterDecidesTheTie) {
  auto r = autonomous({{"first_side", "right"}});
  ScriptedMap map;
  map.script = {blocked(), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, -45}));
  EXPECT_NEAR(r.last<VelocityCommand>("cmd")->vy, -0.5 * std::sin(45 * kDeg), kEps);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "evade_right");
}

TEST(Autonomous, BlockedHalfLeftFallsBackToHalfRight) {
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(), blocked(0.3), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, -45}));
  auto c = r.last<VelocityCommand>("cmd");
  EXPECT_NEAR(c->vx, 0.5 * std::cos(45 * kDeg), kEps);
  EXPECT_NEAR(c->vy, -0.5 * std::sin(45 * kDeg), kEps);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "evade_right");
}

TEST(Autonomous, EvasionSidesAreBalanced) {
  // cycle = 16 baseline ticks + 10 evasion ticks: decisions at ticks 17, 43, 69
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(), free_(),  // tie -> left first: free (left 1, right 0)
                blocked(), blocked(),
                free_(),              // right first (less evaded): blocked, left free (2:0)
                blocked(), free_()};  // right first again: free (2:1)
  map.attach(r);
  const int cycle = kBaselineTicks + kStepTicks;
  r.advance_to(tick(kFirstDecision + 2 * cycle));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, 0, -45, 45, 0, -45}));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_GT(cmd_at(cmds, kFirstDecision).vy, 0.0);
  EXPECT_GT(cmd_at(cmds, kFirstDecision + cycle).vy, 0.0);
  EXPECT_LT(cmd_at(cmds, kFirstDecision + 2 * cycle).vy, 0.0);
  for (int d = 0; d < 3; ++d)
    EXPECT_EQ(map.queries[d == 0 ? 0 : d == 1 ? 2 : 5].stamp, tick(kFirstDecision + d * cycle));
  // after 2 left and 1 right, both counts differ by one: next time right is first again
  r.clear_outputs();
  map.script = {blocked(), free_()};
  r.advance_to(tick(kFirstDecision + 3 * cycle));
  EXPECT_EQ(map.alphas_deg().back(), -45);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "evade_right");
}

TEST(Autonomous, BothDiagonalsBlockedStepsSidewaysToTheLessEvadedSide) {
  // first an evasion to the left, so that right is the less evaded side afterwards
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(), free_(),                         // evade left
                blocked(), blocked(), blocked(), free_()};  // -45, +45 blocked, -90 free
  map.attach(r);
  const int cycle = kBaselineTicks + kStepTicks;
  const int second = kFirstDecision + cycle;
  r.advance_to(tick(second + kSidestepTicks));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, 0, -45, 45, -90}));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  double y = 0;
  for (int k = second; k < second + kSidestepTicks; ++k) {
    EXPECT_EQ(cmd_at(cmds, k).vx, 0.0);
    EXPECT_EQ(cmd_at(cmds, k).vy, -0.5);
    y += cmd_at(cmds, k).vy * 0.1;
  }
  EXPECT_NEAR(y, -0.25, kEps);  // sidestep_distance to the right
  EXPECT_EQ(cmd_at(cmds, second + kSidestepTicks).vz, 0.5) << "then the cycle repeats";
  auto st = r.outputs<ControllerState>("state");
  auto it = std::find_if(st.begin(), st.end(),
                         [](const auto& s) { return s->state == "sidestep_right"; });
  ASSERT_NE(it, st.end());
  EXPECT_EQ((*it)->level, Level::kWarning);
}

TEST(Autonomous, SidestepWithoutCheckIsTheThesisBehaviour) {
  auto r = autonomous({{"check_sidestep", false}});
  ScriptedMap map;
  map.script = {blocked(), blocked(), blocked()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, -45}));  // no +-90 query
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vy, 0.5);              // the tie side: left
  EXPECT_EQ(r.last<ControllerState>("state")->state, "sidestep_left");
}

TEST(Autonomous, SidestepsDoNotCountAsEvasions) {
  // a sidestep does not change the balance: a wide wall is passed on one side
  auto r = autonomous({{"check_sidestep", false}});
  ScriptedMap map;
  map.script = {blocked(), blocked(), blocked(),   // sidestep left (tie)
                blocked(), blocked(), blocked()};  // still tie: left first, sidestep left again
  map.attach(r);
  const int cycle = kBaselineTicks + kSidestepTicks;
  r.advance_to(tick(kFirstDecision + cycle));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, -45, 0, 45, -45}));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vy, 0.5);
}

TEST(Autonomous, EverythingBlockedHoversTrappedThenRetries) {
  auto r = autonomous();
  ScriptedMap map;
  map.fallback = blocked();
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 10));  // hold_s 1.0 = 10 ticks of hover, then baseline
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, -45, 90, -90}));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  for (int k = kFirstDecision; k < kFirstDecision + 10; ++k) {
    EXPECT_TRUE(cmd_at(cmds, k).hover) << k;
    EXPECT_EQ(cmd_at(cmds, k).vx, 0.0);
    EXPECT_EQ(cmd_at(cmds, k).vy, 0.0);
    EXPECT_EQ(cmd_at(cmds, k).vz, 0.0);
  }
  EXPECT_FALSE(cmd_at(cmds, kFirstDecision + 10).hover);
  EXPECT_EQ(cmd_at(cmds, kFirstDecision + 10).vz, 0.5);
  auto st = r.outputs<ControllerState>("state");
  ASSERT_GE(st.size(), 2u);
  EXPECT_EQ(st[1]->state, "trapped");
  EXPECT_EQ(st[1]->level, Level::kAlert);
}

TEST(Autonomous, MissingReplyHoversWithTheReason) {
  auto r = autonomous();
  ScriptedMap map;
  map.script = {no_reply(), no_reply(), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 20));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  // No baseline motion while the map cannot be asked: it would move the drone unchecked. The
  // controller hovers and asks again after each hold_s, and flies on once the map answers.
  for (int k = kFirstDecision; k < kFirstDecision + 20; ++k)
    EXPECT_TRUE(cmd_at(cmds, k).hover) << k;
  EXPECT_FALSE(cmd_at(cmds, kFirstDecision + 20).hover) << "the map answered again";
  EXPECT_GT(cmd_at(cmds, kFirstDecision + 20).vx, 0.0) << "forward once the way is free";
  EXPECT_EQ(map.queries.size(), 3u);
  EXPECT_EQ(r.counter("failsafe_timeout"), 2);
  auto st = r.outputs<ControllerState>("state");
  ASSERT_GE(st.size(), 2u);
  EXPECT_EQ(st[1]->state, "hover_failsafe");
  EXPECT_EQ(st[1]->level, Level::kWarning);
  EXPECT_NE(st[1]->reason.find("no reply within 50 ms"), std::string::npos) << st[1]->reason;
}

TEST(Autonomous, MissingReplyOnASideQueryStopsTheDecision) {
  auto r = autonomous();
  ScriptedMap map;
  map.script = {blocked(), no_reply(), free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45}));  // -45 is never asked
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "hover_failsafe");
}

TEST(Autonomous, NoServerWiredHovers) {
  auto r = autonomous();  // no answer(): the harness reports kUnavailable
  r.advance_to(tick(kFirstDecision));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.counter("failsafe_unavailable"), 1);
}

TEST(Autonomous, OldMapHoversFreshEnoughMapFlies) {
  auto r = autonomous();
  ScriptedMap map;
  Reply old = free_();
  old.map_age_s = 3.5;  // > max_map_age_s 3.0
  map.script = {old};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.counter("failsafe_map_age"), 1);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "hover_failsafe");
  EXPECT_NE(st->reason.find("3.50 s old"), std::string::npos) << st->reason;

  auto r2 = autonomous();
  ScriptedMap map2;
  Reply ok = free_();
  ok.map_age_s = 2.9;
  map2.script = {ok};
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  EXPECT_EQ(r2.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(Autonomous, EmptyMapIsToleratedForMaxEmptyThenHovers) {
  Reply empty = free_();
  empty.empty = true;  // map_age is huge for an empty map; it must not count
  auto r = autonomous();
  ScriptedMap map;
  map.fallback = empty;
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5) << "1.7 s empty < max_empty_s 5";

  auto r2 = autonomous({{"max_empty_s", 1.0}});
  ScriptedMap map2;
  map2.fallback = empty;
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  EXPECT_TRUE(r2.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r2.counter("failsafe_map_empty"), 1);
}

TEST(Autonomous, AMapThatEmptiesByItselfIsAFailSafeAtOnce) {
  // The ground restarts: its new map is empty, though the controller never reset it. What lies
  // ahead is unknown: the drone hovers (and makes its baseline motion for new key images) until
  // the map holds clouds again, never the max_empty_s grace of a start or a reset.
  Reply empty = free_();
  empty.empty = true;
  auto r = autonomous();
  ScriptedMap map;
  map.script = {free_()};  // the first decision: a map with clouds, forward is free
  map.fallback = empty;    // from then on, the restarted server's empty map
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  // the step, the next baseline motion, then the next decision meets the empty map
  const int next_decision = kFirstDecision + kStepTicks + kBaselineTicks;
  r.advance_to(tick(next_decision));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.counter("failsafe_map_lost"), 1);
  EXPECT_EQ(r.counter("failsafe_map_empty"), 0);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "hover_failsafe");
  EXPECT_NE(st->reason.find("lost its clouds"), std::string::npos) << st->reason;
  // no forward command while the map stays empty, however long
  const std::size_t before = r.outputs<VelocityCommand>("cmd").size();
  r.advance_to(tick(next_decision + 200));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  for (std::size_t i = before; i < cmds.size(); ++i)
    ASSERT_LE(cmds[i]->vx, 0.0) << "a forward command on an empty map, tick " << i;
  EXPECT_GT(r.counter("failsafe_map_lost"), 1);
  // once the map holds clouds again, the drone flies on
  map.fallback = free_();
  r.advance_to(tick(next_decision + 260));
  bool forward = false;
  for (const auto& c : r.outputs<VelocityCommand>("cmd")) forward = forward || c->vx > 0;
  EXPECT_TRUE(forward);
  // a reset by the controller itself (the operator's) empties the map as expected: the grace
  // of max_empty_s applies again
  auto r2 = autonomous();
  ScriptedMap map2;
  map2.script = {free_()};
  map2.fallback = empty;
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  dfg::msg::Trigger reset;
  reset.stamp = r2.now();
  r2.push("reset", reset);
  r2.advance_to(tick(next_decision));
  EXPECT_EQ(r2.counter("failsafe_map_lost"), 0);
  EXPECT_EQ(r2.last<VelocityCommand>("cmd")->vx, 0.5) << "within max_empty_s of the reset";
}

TEST(Autonomous, MalformedRepliesAreFailSafes) {
  Reply stale = free_();
  stale.wrong_stamp = true;  // the reply of another query
  Reply nan = free_();
  nan.hit_rate = std::numeric_limits<double>::quiet_NaN();
  for (const Reply& bad : {stale, nan}) {
    auto r = autonomous();
    ScriptedMap map;
    map.script = {bad};
    map.attach(r);
    r.advance_to(tick(kFirstDecision));
    EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
    EXPECT_EQ(r.counter("failsafe_bad_reply"), 1);
  }
}

TEST(Autonomous, UnknownSpaceIsAnObstacleWhenAsked) {
  Reply unexplored = free_();
  unexplored.unknown_rate = 0.6;
  auto r = autonomous({{"unknown_is_unsafe", true}});
  ScriptedMap map;
  map.script = {unexplored, free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision));
  ASSERT_EQ(map.queries.size(), 2u);
  EXPECT_TRUE(map.queries[0].unknown_is_unsafe);
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45}));
  EXPECT_EQ(r.last<ControllerState>("state")->state, "evade_left");

  auto r2 = autonomous();  // default: unknown space is not looked at
  ScriptedMap map2;
  map2.script = {unexplored};
  map2.attach(r2);
  r2.advance_to(tick(kFirstDecision));
  EXPECT_FALSE(map2.queries[0].unknown_is_unsafe);
  EXPECT_EQ(r2.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(Autonomous, MonitoringAbortsAMotionThatBecameUnsafe) {
  auto r = autonomous({{"check_during_motion", true}});
  ScriptedMap map;
  map.script = {free_(), free_(), blocked()};  // decision, tick 18 ok, tick 19 blocked
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 3));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(map.queries[1].stamp, tick(kFirstDecision + 1));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_EQ(cmd_at(cmds, kFirstDecision).vx, 0.5);
  EXPECT_EQ(cmd_at(cmds, kFirstDecision + 1).vx, 0.5);
  EXPECT_TRUE(cmd_at(cmds, kFirstDecision + 2).hover);  // aborted at once
  EXPECT_EQ(cmd_at(cmds, kFirstDecision + 3).vz, 0.5);  // then a new cycle
  auto st = state_names(r);
  EXPECT_EQ(st, (std::vector<std::string>{"baseline", "forward", "abort", "baseline"}));
}

TEST(Autonomous, MonitoringChecksTheEvasionDirection) {
  auto r = autonomous({{"check_during_motion", true}});
  ScriptedMap map;
  map.script = {blocked(), blocked(), free_(), free_()};  // evade right, then monitor at -45
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 1));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 45, -45, -45}));
}

TEST(Autonomous, GoalDistanceFromCommandsThenFromPose) {
  // 2 forward steps of 0.5 m reach 1 m; then hover
  auto r = autonomous({{"goal_distance", 1.0}});
  ScriptedMap map;
  map.attach(r);
  const int cycle = kBaselineTicks + kStepTicks;
  r.advance_to(tick(2 * cycle + 5));
  EXPECT_EQ(map.queries.size(), 2u);
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_EQ(cmd_at(cmds, 2 * cycle).vx, 0.5);
  for (int k = 2 * cycle + 1; k <= 2 * cycle + 5; ++k) EXPECT_TRUE(cmd_at(cmds, k).hover) << k;
  EXPECT_EQ(r.last<ControllerState>("state")->state, "goal_reached");

  // measured: the camera's z axis is forward at start (W = camera frame at start-up)
  auto r2 = autonomous({{"goal_distance", 1.0}});
  ScriptedMap map2;
  map2.attach(r2);
  r2.push("pose", pose_at(tick(1), 0.0, 0.0, 0.0));
  r2.push("pose", pose_at(tick(2), 0.3, -0.1, 0.9));  // 0.9 m forward: not yet
  r2.advance_to(tick(3));
  EXPECT_FALSE(r2.last<VelocityCommand>("cmd")->hover);
  r2.push("pose", pose_at(tick(4), 2.0, 0.0, 1.05));  // sideways drift does not count
  r2.advance_to(tick(4));
  EXPECT_TRUE(r2.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r2.last<ControllerState>("state")->state, "goal_reached");
}

TEST(Autonomous, OperatorLandHaltsAndTakeOffResumes) {
  auto r = autonomous();
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(3));
  VelocityCommand land;
  land.stamp = tick(3) + 1;
  land.action = VelocityCommand::Action::kLand;
  r.push("operator_cmd", land);
  r.step();
  auto forwarded = r.last<VelocityCommand>("cmd");
  EXPECT_EQ(forwarded->action, VelocityCommand::Action::kLand);
  r.advance_to(tick(5));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "halted");
  VelocityCommand takeoff = land;
  takeoff.stamp = tick(5) + 1;
  takeoff.action = VelocityCommand::Action::kTakeOff;
  r.push("operator_cmd", takeoff);
  r.advance_to(tick(6));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vz, 0.5);  // a new cycle
  EXPECT_EQ(r.counter("forwarded_actions"), 2);
}

TEST(Autonomous, WorksWithoutBaselineMotion) {
  auto r = autonomous({{"baseline_amplitude", 0.0}});
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(1));
  EXPECT_EQ(map.queries.size(), 1u);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  r.advance_to(tick(11));  // after 10 forward ticks: decide again at once
  EXPECT_EQ(map.queries.size(), 2u);
}

TEST(Autonomous, SettleHoversBeforeTheDecision) {
  auto r = autonomous({{"settle_s", 0.3}});
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 2));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(map.queries.size(), 0u);
  r.advance_to(tick(kFirstDecision + 3));
  ASSERT_EQ(map.queries.size(), 1u);
  EXPECT_EQ(map.queries[0].stamp, tick(kFirstDecision + 3));
}

// ---------------------------------------------------------------- assisted (5.2.2)

TEST(Assisted, QueryDirectionFollowsTheCommand) {
  struct Case {
    double vx, vy, vz, alpha_deg, beta_deg;
  };
  const Case cases[] = {
      {0.5, 0.0, 0.0, 0, 0},    {0.0, 0.5, 0.0, 90, 0},
      {0.5, 0.5, 0.0, 45, 0},   {0.5, -0.5, 0.0, -45, 0},
      {-0.5, 0.0, 0.0, 180, 0}, {0.5, 0.0, 0.5, 0, 45},
      {0.0, 0.0, -0.4, 0, -90}, {0.3, 0.4, 0.5, std::atan2(0.4, 0.3) / kDeg, 45},
  };
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  map.attach(r);
  int k = 0;
  for (const Case& c : cases) {
    ++k;
    r.push("operator_cmd", velocity(tick(k - 1) + 1, c.vx, c.vy, c.vz));
    r.advance_to(tick(k));
    ASSERT_EQ(map.queries.size(), static_cast<std::size_t>(k));
    EXPECT_NEAR(map.queries.back().alpha, c.alpha_deg * kDeg, 1e-12) << k;
    EXPECT_NEAR(map.queries.back().beta, c.beta_deg * kDeg, 1e-12) << k;
    auto out = r.last<VelocityCommand>("cmd");
    EXPECT_EQ(out->vx, c.vx);
    EXPECT_EQ(out->vy, c.vy);
    EXPECT_EQ(out->vz, c.vz);
    EXPECT_FALSE(out->hover);
    EXPECT_EQ(out->stamp, tick(k));
  }
}

TEST(Assisted, SafeCommandPassesWithTheBaselineMotionAdded) {
  auto r = assisted();
  ScriptedMap map;
  map.attach(r);
  double z = 0;
  for (int k = 1; k <= 16; ++k) {
    auto c = velocity(tick(k - 1) + 2, 0.4, 0.1, 0.0);  // the gamepad repeats it
    c.yaw_rate = 0.2;
    r.push("operator_cmd", c);
    r.advance_to(tick(k));
    auto out = r.last<VelocityCommand>("cmd");
    EXPECT_EQ(out->vx, 0.4);
    EXPECT_EQ(out->vy, 0.1);
    EXPECT_EQ(out->yaw_rate, 0.2);
    EXPECT_EQ(std::abs(out->vz), 0.5) << k;
    z += out->vz * 0.1;
  }
  EXPECT_NEAR(z, 0.0, kEps);  // one full baseline cycle
  EXPECT_EQ(map.queries.size(), 16u);
  for (const auto& q : map.queries)
    EXPECT_EQ(q.beta, 0.0) << "the baseline is not part of the direction";
  EXPECT_EQ(r.last<ControllerState>("state")->state, "pass");
}

// baseline_axis_deg tilts the baseline motion into the drone's y-z plane (a vertical edge
// straight ahead gets no parallax from an up-and-down motion): the operator's command passes
// unchanged but for the baseline's two components, which keep their ratio, deviate by the
// amplitude along the axis and come back; the query still asks the operator's direction.
TEST(Assisted, TiltedBaselineAxisAddsASidewaysPartAndComesBack) {
  auto r = assisted({{"baseline_axis_deg", 30.0}});
  ScriptedMap map;
  map.attach(r);
  double y = 0, z = 0, y_max = 0, z_max = 0;
  for (int k = 1; k <= 16; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.4, 0.1, 0.0));
    r.advance_to(tick(k));
    auto out = r.last<VelocityCommand>("cmd");
    ASSERT_TRUE(out);
    EXPECT_EQ(out->vx, 0.4);
    const double by = out->vy - 0.1;
    EXPECT_NEAR(std::hypot(by, out->vz), 0.5, kEps) << k;  // the speed along the axis
    EXPECT_NEAR(by, std::tan(30.0 * M_PI / 180.0) * out->vz, kEps) << k;
    y += by * 0.1;
    z += out->vz * 0.1;
    y_max = std::max(y_max, y);
    z_max = std::max(z_max, z);
  }
  EXPECT_NEAR(std::hypot(y_max, z_max), 0.2, kEps);  // +-amplitude along the axis
  EXPECT_NEAR(y, 0.0, kEps);
  EXPECT_NEAR(z, 0.0, kEps);
  for (const auto& q : map.queries) {
    EXPECT_EQ(q.beta, 0.0) << "the baseline is not part of the direction";
    EXPECT_NEAR(q.alpha, std::atan2(0.1, 0.4), kEps);
  }
  // side to side: no vertical part at all
  auto side = assisted({{"baseline_axis_deg", 90.0}});
  ScriptedMap map2;
  map2.attach(side);
  side.push("operator_cmd", velocity(1, 0.4, 0.0, 0.0));
  side.advance_to(tick(1));
  EXPECT_NEAR(side.last<VelocityCommand>("cmd")->vz, 0.0, kEps);
  EXPECT_NEAR(side.last<VelocityCommand>("cmd")->vy, 0.5, kEps);
}

TEST(Assisted, UnsafeCommandHoversAlertsAndHoldsUntilReset) {
  auto r = assisted();
  ScriptedMap map;
  map.script = {free_(), blocked(0.3)};
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  r.advance_to(tick(2));
  auto held = r.last<VelocityCommand>("cmd");
  EXPECT_TRUE(held->hover);
  EXPECT_EQ(held->vx, 0.0);
  EXPECT_EQ(held->vz, 0.0);
  auto alert = r.last<ControllerState>("state");
  EXPECT_EQ(alert->state, "hold_obstacle");
  EXPECT_EQ(alert->level, Level::kAlert);
  EXPECT_EQ(alert->hit_rate, 0.3);
  EXPECT_EQ(alert->stamp, tick(2));
  EXPECT_EQ(r.counter("alerts"), 1);

  // the hold stays, new commands are not even checked, the alert is published once
  const auto states_before = r.outputs<ControllerState>("state").size();
  for (int k = 3; k <= 8; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 1, 0.0, 0.5, 0));
    r.advance_to(tick(k));
    EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover) << k;
  }
  EXPECT_EQ(map.queries.size(), 2u);
  EXPECT_EQ(r.outputs<ControllerState>("state").size(), states_before);
  EXPECT_TRUE(r.outputs<Trigger>("map_reset").empty());

  // reset: releases the hold, asks the map to clear itself
  Trigger reset;
  reset.stamp = tick(8) + 5;
  r.push("reset", reset);
  r.step();
  auto mr = r.outputs<Trigger>("map_reset");
  ASSERT_EQ(mr.size(), 1u);
  EXPECT_EQ(mr[0]->stamp, reset.stamp);
  r.advance_to(tick(9));
  auto after = r.last<VelocityCommand>("cmd");
  EXPECT_EQ(map.queries.size(), 2u) << "the command from before the reset is not replayed";
  EXPECT_NE(after->vz, 0.0);  // baseline motion only
  EXPECT_EQ(after->vx, 0.0);
  r.push("operator_cmd", velocity(tick(9) + 1, 0.0, 0.5, 0));
  r.advance_to(tick(10));
  EXPECT_EQ(map.queries.size(), 3u);
  EXPECT_NEAR(map.queries.back().alpha, 90 * kDeg, kEps);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vy, 0.5);
}

TEST(Assisted, MissingReplyHoversForThatTickOnly) {
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  map.script = {no_reply(), free_()};
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "hover_failsafe");
  EXPECT_EQ(st->level, Level::kWarning);
  EXPECT_EQ(r.counter("failsafe_timeout"), 1);
  r.advance_to(tick(2));  // not latched: the next answer lets it pass
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  EXPECT_EQ(r.counter("alerts"), 0);
}

TEST(Assisted, OldMapHovers) {
  auto r = assisted();
  ScriptedMap map;
  Reply old = free_();
  old.map_age_s = 10.0;
  map.fallback = old;
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.counter("failsafe_map_age"), 1);
}

// The `check` output carries every judged reply as it came: the map age behind each decision,
// including the ones that made the controller hover; a query without reply publishes nothing.
TEST(Assisted, EveryJudgedReplyIsPublishedOnCheckWithItsMapAge) {
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  Reply fresh = free_();
  fresh.map_age_s = 0.4;
  Reply old = free_();
  old.map_age_s = 3.5;  // > max_map_age_s 3.0
  map.script = {fresh, no_reply(), old, fresh};
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  for (int k = 1; k <= 4; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.5, 0, 0));
    r.advance_to(tick(k));
  }
  auto checks = r.outputs<MapQueryResult>("check");
  auto cmds = r.outputs<VelocityCommand>("cmd");
  ASSERT_EQ(map.queries.size(), 4u);
  ASSERT_EQ(checks.size(), 3u) << "the tick without a reply has no check";
  EXPECT_EQ(checks[0]->query_stamp, tick(1));
  EXPECT_EQ(checks[0]->map_age, from_seconds(0.4));
  EXPECT_EQ(checks[1]->query_stamp, tick(3));
  EXPECT_EQ(checks[1]->map_age, from_seconds(3.5));
  EXPECT_EQ(checks[2]->query_stamp, tick(4));
  // the command of each tick follows its check: the old map's tick hovers
  ASSERT_EQ(cmds.size(), 4u);
  EXPECT_EQ(cmd_at(cmds, 1).vx, 0.5);
  EXPECT_TRUE(cmd_at(cmds, 2).hover);
  EXPECT_TRUE(cmd_at(cmds, 3).hover);
  EXPECT_EQ(cmd_at(cmds, 3).stamp, checks[1]->query_stamp);
  EXPECT_EQ(cmd_at(cmds, 4).vx, 0.5);
}

// capture_to_command: from the newest cloud's stamp in the map (its image's capture) to the
// first command decided on it, once per new capture; a map that did not change, an empty map, a
// reply that belongs to another query and an older stamp add nothing.
TEST(Assisted, CaptureToCommandIsObservedOncePerNewCapture) {
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  auto captured = [](double s) {
    Reply x = free_();
    x.capture_s = s;
    return x;
  };
  Reply empty = free_();
  empty.empty = true;
  Reply wrong = captured(0.35);
  wrong.wrong_stamp = true;
  map.script = {captured(0.05), captured(0.05), captured(0.22), empty,
                wrong,          captured(0.2),  captured(0.58)};
  map.attach(r);
  for (int k = 1; k <= 7; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.5, 0, 0));
    r.advance_to(tick(k));
  }
  ASSERT_EQ(map.queries.size(), 7u);
  EXPECT_EQ(r.observed("capture_to_command"),
            (std::vector<Nanos>{tick(1) - from_seconds(0.05), tick(3) - from_seconds(0.22),
                                tick(7) - from_seconds(0.58)}));
  EXPECT_TRUE(r.observed("no_such_distribution").empty());
}

// stop: distance. At 0.5 m/s the stopping distance is 1.2 + 0.5 * (0.2 + 0.4) = 1.5 m: an
// obstacle seen farther is approached (the command passes, state "approach", counted), one
// within it holds as first_hit would; the hold stays.
TEST(Assisted, DistanceRuleApproachesUntilTheStoppingDistanceThenHolds) {
  auto r = assisted({{"assisted_baseline", false}, {"stop", "distance"}});
  ScriptedMap map;
  map.script = {at(2.4), at(1.9), at(1.55), at(1.45), at(3.0)};
  map.attach(r);
  for (int k = 1; k <= 5; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.5, 0, 0));
    r.advance_to(tick(k));
  }
  auto cmds = r.outputs<VelocityCommand>("cmd");
  ASSERT_EQ(cmds.size(), 5u);
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(cmd_at(cmds, k).vx, 0.5) << "tick " << k;
  EXPECT_TRUE(cmd_at(cmds, 4).hover);
  EXPECT_TRUE(cmd_at(cmds, 5).hover) << "the hold stays, whatever the map says";
  EXPECT_EQ(map.queries.size(), 4u) << "no query while holding";
  EXPECT_EQ(r.counter("approaching"), 3);
  EXPECT_EQ(r.counter("alerts"), 1);
  auto states = state_names(r);
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.front(), "approach");
  EXPECT_EQ(states.back(), "hold_obstacle");
  const auto& hold = *r.last<ControllerState>("state");
  EXPECT_NE(hold.reason.find("median distance 1.45 m"), std::string::npos) << hold.reason;
  EXPECT_NE(hold.reason.find("stopping distance 1.50 m"), std::string::npos) << hold.reason;
  // first_hit (the thesis, the default) holds at the first of them
  auto t = assisted({{"assisted_baseline", false}});
  ScriptedMap tm;
  tm.script = {at(2.4)};
  tm.attach(t);
  t.push("operator_cmd", velocity(1, 0.5, 0, 0));
  t.advance_to(tick(1));
  EXPECT_TRUE(t.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(t.counter("approaching"), 0);
}

// The check reaches the stopping distance when it is longer than d_crit (fast commands), and
// the corridor's nearest occupied cell is the distance it judges.
TEST(Assisted, DistanceRuleLooksAsFarAsItNeedsToStop) {
  auto r = assisted({{"assisted_baseline", false}, {"stop", "distance"}, {"check", "corridor"}});
  ScriptedMap map;
  Reply far_cell = corridor_reply(1, 3);
  far_cell.nearest = 2.2;
  map.script = {far_cell, far_cell};
  map.attach(r);
  forward_ticks(r, {0.5, 2.0});
  ASSERT_EQ(map.queries.size(), 2u);
  EXPECT_DOUBLE_EQ(map.queries[0].d_crit, 2.0) << "1.5 m stopping distance: d_crit";
  EXPECT_DOUBLE_EQ(map.queries[1].d_crit, 1.2 + 2.0 * 0.6) << "2 m/s: 2.4 m";
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_EQ(cmd_at(cmds, 1).vx, 0.5) << "2.2 m > 1.5 m: approach";
  EXPECT_TRUE(cmd_at(cmds, 2).hover) << "2.2 m < 2.4 m at 2 m/s: stop";
}

// A lone occupied cell nearer than the obstacle (one phantom point) does not set how far the
// obstacle is: with corridor_min_cells 3 the query asks for the third nearest cell's distance,
// and the stopping rule judges that one (found in an assisted flight towards a lamp post that
// stopped 2.0 m short: one cell 0.5 m ahead, sixteen on the post at 2.2 m).
TEST(Assisted, ALoneNearCellDoesNotSetTheStoppingDistance) {
  auto r = assisted({{"assisted_baseline", false},
                     {"stop", "distance"},
                     {"check", "corridor"},
                     {"corridor_min_cells", 3}});
  ScriptedMap map;
  Reply post = corridor_reply(17, 1);
  post.nearest = 0.52;
  post.block = 2.2;
  Reply closer = post;
  closer.block = 1.4;
  map.script = {post, closer};
  map.attach(r);
  forward_ticks(r, {0.5, 0.5});
  ASSERT_EQ(map.queries.size(), 2u);
  EXPECT_EQ(map.queries[0].min_cells, 3);
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_EQ(cmd_at(cmds, 1).vx, 0.5) << "the third nearest cell 2.2 m ahead, beyond 1.5 m";
  EXPECT_TRUE(cmd_at(cmds, 2).hover) << "1.4 m: within the stopping distance";
}

// obstacle_memory_s: an obstacle a check found is kept and brought nearer by the commanded
// motion (0.05 m a tick at 0.5 m/s) while later checks find nothing, as a 2 cm cable was lost
// in an assisted flight (found 1.76 m ahead, then for 1.4 s nothing nearer than 2 m, found
// again 1.14 m ahead); an obstacle a check finds replaces the memory, farther too.
TEST(Assisted, ARememberedObstacleStopsTheDroneWhenTheMapLosesIt) {
  auto fly = [&](NodeRunner& r, ScriptedMap& map, std::deque<Reply> script) {
    map.script = std::move(script);
    map.attach(r);
    for (int k = 1; k <= 8; ++k) {
      r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.5, 0, 0));
      r.advance_to(tick(k));
    }
    return r.outputs<VelocityCommand>("cmd");
  };
  const dfg::Value::Map with_memory = {
      {"assisted_baseline", false}, {"stop", "distance"}, {"obstacle_memory_s", 1.0}};
  const std::deque<Reply> lost = {at(1.78), free_(), free_(), free_(),
                                  free_(),  free_(), free_(), free_()};
  auto r = assisted(with_memory);
  ScriptedMap map;
  auto cmds = fly(r, map, lost);
  ASSERT_EQ(cmds.size(), 8u);
  // ahead: 1.78, 1.73, 1.68, 1.63, 1.58, 1.53 > 1.5: approach; 1.48: hold
  for (int k = 1; k <= 6; ++k) EXPECT_EQ(cmd_at(cmds, k).vx, 0.5) << "tick " << k;
  EXPECT_TRUE(cmd_at(cmds, 7).hover);
  EXPECT_TRUE(cmd_at(cmds, 8).hover) << "the hold stays";
  EXPECT_EQ(r.counter("approaching"), 6);
  EXPECT_EQ(r.counter("remembered_stops"), 1);
  const auto& hold = *r.last<ControllerState>("state");
  EXPECT_EQ(hold.state, "hold_obstacle");
  EXPECT_NE(hold.reason.find("obstacle seen 1.78 m ahead 0.6 s ago, 1.48 m ahead"),
            std::string::npos)
      << hold.reason;
  // a farther obstacle found replaces it: 1.95, then 1.90 ... 1.65 by the motion, all > 1.5
  auto f = assisted(with_memory);
  ScriptedMap fm;
  std::deque<Reply> farther = lost;
  farther[1] = at(1.95);
  auto fcmds = fly(f, fm, farther);
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(cmd_at(fcmds, k).vx, 0.5) << "tick " << k;
  EXPECT_EQ(f.counter("alerts"), 0);
  // without it each check stands alone: the free map lets the drone fly on
  auto t = assisted({{"assisted_baseline", false}, {"stop", "distance"}});
  ScriptedMap tm;
  auto tcmds = fly(t, tm, lost);
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(cmd_at(tcmds, k).vx, 0.5) << "tick " << k;
  EXPECT_EQ(t.counter("alerts"), 0);
  EXPECT_EQ(t.counter("remembered_stops"), 0);
}

// The memory ends after obstacle_memory_s, and when the command turns away from the obstacle
// (by more than the corridor's radius subtends at its distance); a turn back finds it gone.
TEST(Assisted, ObstacleMemoryEndsWithItsTimeAndWithTheDirection) {
  auto r =
      assisted({{"assisted_baseline", false}, {"stop", "distance"}, {"obstacle_memory_s", 0.3}});
  ScriptedMap map;
  map.script = {at(1.9), free_(), free_(), free_(), free_()};
  map.attach(r);
  for (int k = 1; k <= 5; ++k) {
    r.push("operator_cmd", velocity(tick(k - 1) + 2, 0.5, 0, 0));
    r.advance_to(tick(k));
  }
  auto states = state_names(r);
  // 1.9, then remembered 1.85, 1.80, 1.75 (0.3 s old), then forgotten
  EXPECT_EQ(r.counter("approaching"), 4);
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.back(), "pass");
  EXPECT_EQ(r.counter("alerts"), 0);

  auto turn =
      assisted({{"assisted_baseline", false}, {"stop", "distance"}, {"obstacle_memory_s", 5.0}});
  ScriptedMap tm;
  tm.script = {at(1.7), free_(), free_()};
  tm.attach(turn);
  turn.push("operator_cmd", velocity(1, 0.5, 0, 0));
  turn.advance_to(tick(1));
  turn.push("operator_cmd", velocity(tick(1) + 1, 0, 0.5, 0));  // to the left
  turn.advance_to(tick(2));
  turn.push("operator_cmd", velocity(tick(2) + 1, 0.5, 0, 0));  // ahead again
  turn.advance_to(tick(3));
  auto cmds = turn.outputs<VelocityCommand>("cmd");
  ASSERT_EQ(cmds.size(), 3u);
  EXPECT_EQ(cmd_at(cmds, 2).vy, 0.5);
  EXPECT_EQ(cmd_at(cmds, 3).vx, 0.5) << "forgotten when the command turned away";
  EXPECT_EQ(turn.counter("approaching"), 1);
  EXPECT_EQ(turn.counter("alerts"), 0);
}

TEST(Assisted, UnexploredDirectionHoversWithoutLatching) {
  auto r = assisted({{"unknown_is_unsafe", true}, {"unknown_rate_max", 0.5}});
  ScriptedMap map;
  Reply unexplored = free_();
  unexplored.unknown_rate = 0.5;
  Reply explored = free_();
  explored.unknown_rate = 0.4;
  map.script = {unexplored, explored};
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "hover_unknown");
  r.advance_to(tick(2));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(Assisted, NoCommandMeansNoQueryAndBaselineOnly) {
  auto r = assisted();
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(4));
  EXPECT_EQ(map.queries.size(), 0u);
  auto out = r.last<VelocityCommand>("cmd");
  EXPECT_EQ(out->vx, 0.0);
  EXPECT_EQ(out->vz, 0.5);
  EXPECT_FALSE(out->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "idle");

  auto r2 = assisted({{"assisted_baseline", false}});
  r2.advance_to(tick(1));
  EXPECT_TRUE(r2.last<VelocityCommand>("cmd")->hover);
}

TEST(Assisted, StaleOperatorCommandExpires) {
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(5));  // 0.5 s after it arrived: still valid
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  r.advance_to(tick(6));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(map.queries.size(), 5u);
  auto st = r.last<ControllerState>("state");
  EXPECT_EQ(st->state, "idle");
  EXPECT_EQ(st->level, Level::kWarning);
}

TEST(Assisted, OperatorHoverAndActionsPassUnchecked) {
  auto r = assisted();
  ScriptedMap map;
  map.attach(r);
  VelocityCommand hover;
  hover.stamp = 1;
  hover.hover = true;
  r.push("operator_cmd", hover);
  r.advance_to(tick(1));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  VelocityCommand emergency;
  emergency.stamp = tick(1) + 1;
  emergency.action = VelocityCommand::Action::kEmergency;
  r.push("operator_cmd", emergency);
  r.step();
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->action, VelocityCommand::Action::kEmergency);
  EXPECT_EQ(map.queries.size(), 0u);
}

// ---------------------------------------------------------------- bad input

TEST(BadInput, NanOperatorCommandIsDroppedAndHovers) {
  auto r = assisted();
  ScriptedMap map;
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.push("operator_cmd", velocity(tick(1) + 1, nan, 0, 0));
  r.step();
  EXPECT_EQ(r.counter("dropped_nan"), 1);
  auto now = r.last<VelocityCommand>("cmd");
  EXPECT_TRUE(now->hover) << "hover at once";
  EXPECT_EQ(now->stamp, tick(1));
  r.advance_to(tick(3));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "hover_bad_input");
  EXPECT_EQ(map.queries.size(), 1u);
  r.push("operator_cmd", velocity(tick(3) + 1, 0.0, 0.0, std::numeric_limits<double>::infinity()));
  r.step();
  EXPECT_EQ(r.counter("dropped_nan"), 2);
  r.push("operator_cmd", velocity(tick(3) + 2, 0.5, 0, 0));
  r.advance_to(tick(4));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(BadInput, OutOfOrderOperatorCommandIsDropped) {
  auto r = assisted({{"assisted_baseline", false}});
  ScriptedMap map;
  map.attach(r);
  r.push("operator_cmd", velocity(100, 0.5, 0, 0));
  r.push("operator_cmd", velocity(50, 0.0, 0.5, 0));
  r.advance_to(tick(1));
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(BadInput, NanAndOutOfOrderPosesAreDropped) {
  auto r = autonomous({{"goal_distance", 1.0}});
  ScriptedMap map;
  map.attach(r);
  r.push("pose", pose_at(10, 0, 0, 0));
  r.push("pose", pose_at(20, 0, 0, std::numeric_limits<double>::quiet_NaN()));
  r.push("pose", pose_at(5, 0, 0, 5.0));  // older than the last good one
  r.advance_to(tick(1));
  EXPECT_EQ(r.counter("dropped_nan_pose"), 1);
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  EXPECT_FALSE(r.last<VelocityCommand>("cmd")->hover) << "goal not reached by a dropped pose";
}

TEST(BadInput, AutonomousIgnoresOperatorVelocities) {
  auto r = autonomous();
  ScriptedMap map;
  map.attach(r);
  r.push("operator_cmd", velocity(1, 2.0, 0, 0));
  r.advance_to(tick(1));
  EXPECT_EQ(r.counter("ignored_operator_cmd"), 1);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);
}

TEST(Contract, ThePluginProvidesTheNodeType) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");  // set by ctest to the build's plugin folder
  if (!dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (run through ctest)";
  dfg::Catalog catalog;
  catalog.load_folder(dir);
  ASSERT_NE(catalog.find("controller"), nullptr);
  auto r = NodeRunner::create(catalog, "controller", {{"mode", "assisted"}});
  ScriptedMap map;
  map.attach(r);
  r.push("operator_cmd", velocity(1, 0.5, 0, 0));
  r.advance_to(tick(1));
  ASSERT_EQ(map.queries.size(), 1u);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(Contract, ParametersAreChecked) {
  EXPECT_THROW(NodeRunner::of<dfg::controller::Controller>({{"mode", "manual"}}), dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<dfg::controller::Controller>({{"hr_max", 1.5}}), dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<dfg::controller::Controller>({{"evade_angle_deg", 90.0}}),
               dfg::ValueError);
  auto r = NodeRunner::of<dfg::controller::Controller>();
  const auto& c = r.contract();
  ASSERT_NE(c.find_client("map"), nullptr);
  EXPECT_EQ(c.find_client("map")->request_type, "dfg.msg.MapQuery");
  EXPECT_EQ(c.find_client("map")->reply_type, "dfg.msg.MapQueryResult");
  EXPECT_TRUE(c.find_input("pose")->optional);
  EXPECT_TRUE(c.find_input("operator_cmd")->optional);
  EXPECT_TRUE(c.find_input("reset")->optional);
  EXPECT_EQ(c.find_output("cmd")->type, "dfg.msg.VelocityCommand");
  EXPECT_EQ(c.find_output("state")->type, "dfg.msg.ControllerState");
  EXPECT_EQ(c.find_output("map_reset")->type, "dfg.msg.Trigger");
}

// ---------------------------------------------------------------- closed loop, known geometry

namespace {
/// A query server over a known world: vertical cylinders (pylons), rays cast horizontally
/// from the collision-check rectangle (sampled every 0.1 m across its width) through the
/// drone's position; hit when a pylon is closer than d_crit.
struct PylonWorld {
  struct Pylon {
    double x, y, r;
  };
  std::vector<Pylon> pylons;
  double px = 0, py = 0;  // drone position (Q at start = world here, x forward, y left)

  MapQueryResult answer(const MapQuery& q) const {
    MapQueryResult m;
    m.stamp = m.query_stamp = q.stamp;
    m.map_empty = false;
    m.map_age = from_seconds(0.3);
    m.map_stamp = q.stamp - m.map_age;
    const double dx = std::cos(q.alpha), dy = std::sin(q.alpha);  // look direction
    const double lx = -dy, ly = dx;                               // across the rectangle
    const int n = static_cast<int>(std::lround(q.width / 0.1));
    std::vector<double> hits;
    for (int i = 0; i <= n; ++i) {
      const double s = -q.width / 2 + q.width * i / n;
      const double ox = px + lx * s, oy = py + ly * s;
      double best = q.d_crit;
      for (const Pylon& p : pylons) {
        // |o + t d - c| = r, smallest t >= 0
        const double cx = p.x - ox, cy = p.y - oy;
        const double b = cx * dx + cy * dy, c = cx * cx + cy * cy - p.r * p.r;
        const double disc = b * b - c;
        if (disc < 0) continue;
        const double t = b - std::sqrt(disc);
        if (t >= 0 && t < best) best = t;
      }
      if (best < q.d_crit) hits.push_back(best);
      ++m.rays;
    }
    m.hits = static_cast<int>(hits.size());
    m.hit_rate = static_cast<double>(m.hits) / m.rays;
    if (!hits.empty()) {
      std::sort(hits.begin(), hits.end());
      m.median_distance = hits[hits.size() / 2];
    }
    return m;
  }
  double clearance() const {  // drone centre to the nearest pylon surface
    double d = 1e9;
    for (const Pylon& p : pylons) d = std::min(d, std::hypot(px - p.x, py - p.y) - p.r);
    return d;
  }
};

struct Flight {
  double min_clearance = 1e9, max_abs_y = 0;
  double final_x = 0, final_y = 0;
  std::vector<std::string> states;
};

Flight fly(PylonWorld world, dfg::Value::Map params, double seconds) {
  auto r = NodeRunner::of<dfg::controller::Controller>(params);
  r.answer<MapQuery, MapQueryResult>(
      "map",
      [&world](const MapQuery& q) -> std::optional<MapQueryResult> { return world.answer(q); });
  Flight f;
  const int n = static_cast<int>(std::lround(seconds / 0.1));
  for (int k = 1; k <= n; ++k) {
    r.advance_to(tick(k));
    auto c = r.last<VelocityCommand>("cmd");
    world.px += c->vx * 0.1;  // the open-loop command is flown exactly here
    world.py += c->vy * 0.1;
    f.min_clearance = std::min(f.min_clearance, world.clearance());
    f.max_abs_y = std::max(f.max_abs_y, std::abs(world.py));
  }
  f.final_x = world.px;
  f.final_y = world.py;
  f.states = state_names(r);
  return f;
}
}  // namespace

TEST(ClosedLoop, PassesAPylonTwoMetresAhead) {
  // thesis 6.5: pylons 2 m in front of the start point; here one pylon of radius 0.3 m
  PylonWorld w;
  w.pylons = {{2.0, 0.0, 0.3}};
  Flight f = fly(w, {{"mode", "autonomous"}}, 60.0);
  EXPECT_GT(f.final_x, 4.0) << "it got past the pylon";
  // the forward step is taken when HR < 0.1, i.e. at most 1 of the 11 rays across the 1 m
  // rectangle hits: the pylon may reach past the outermost ray (0.5 m) but not the next one
  // (0.4 m), so the drone passes with at least about 0.4 m between its centre and the surface
  EXPECT_GT(f.min_clearance, 0.39);
  EXPECT_LT(f.min_clearance, 0.5)
      << "the thesis' HR_max lets the edge ray hit (else this test is not what it says)";
  EXPECT_LT(f.max_abs_y, 2.0) << "went around, not far away";
  EXPECT_NE(std::find(f.states.begin(), f.states.end(), "evade_left"), f.states.end());
}

TEST(ClosedLoop, WideWallIsFollowedSidewaysNeverCrossed) {
  // a 12 m wall of touching pylons 3 m ahead: forward and both diagonals are blocked once
  // it is within d_crit, so the drone steps sideways, to the same side once the evasion
  // counts are even (sidesteps do not change the balance), and never crosses or touches it
  PylonWorld w;
  for (double y = -6.0; y <= 6.0; y += 0.2) w.pylons.push_back({3.0, y, 0.1});
  Flight f = fly(w, {{"mode", "autonomous"}}, 60.0);
  EXPECT_LT(f.final_x, 2.9);
  EXPECT_GT(f.min_clearance, 0.5);
  EXPECT_GT(std::abs(f.final_y), 3.0) << "kept going one way along the wall";
  const auto left = std::count(f.states.begin(), f.states.end(), "sidestep_left");
  const auto right = std::count(f.states.begin(), f.states.end(), "sidestep_right");
  EXPECT_GE(left, 10);  // once the evasion counts are even, the tie side (left) every time
  EXPECT_LE(right, 1);
}

// ---------------------------------------------------------------- look_first

namespace {
/// The camera's pose in W (x right, y down, z forward at the start) for a drone at (x forward,
/// y left) of the start, heading `psi` (rad, left) off the start's.
Pose heading_pose(Nanos stamp, double x, double y, double psi) {
  Pose p;
  p.stamp = stamp;
  const double c = std::cos(psi), s = std::sin(psi);
  p.T.R = {c, 0, -s, 0, 1, 0, s, 0, c};
  p.T.t = {-y, 0, x};
  return p;
}

NodeRunner look_first(dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"mode", "look_first"}};
  for (auto& [k, v] : extra) p[k] = v;
  return NodeRunner::of<dfg::controller::Controller>(p);
}

/// A corridor-mode query server over a flat world that knows only what a camera of +-29.5 deg
/// and 5 m range has had in view: cells of 0.1 m are "seen" once their centre was in the view
/// at a tick (without occlusion); a corridor cell is occupied when it is seen and inside a
/// pylon, unknown when not seen (from unknown_from on).
struct SeeingWorld {
  struct Pylon {
    double x, y, r;
  };
  std::vector<Pylon> pylons;
  double px = 0, py = 0, psi = 0;
  std::set<std::pair<long, long>> seen;

  static long cell(double v) { return static_cast<long>(std::floor(v / 0.1)); }
  void look() {
    for (long i = cell(px - 5); i <= cell(px + 5); ++i)
      for (long j = cell(py - 5); j <= cell(py + 5); ++j) {
        const double cx = (i + 0.5) * 0.1 - px, cy = (j + 0.5) * 0.1 - py;
        const double range = std::hypot(cx, cy);
        const double bearing = std::remainder(std::atan2(cy, cx) - psi, 2 * M_PI);
        if (range < 5.0 && std::abs(bearing) < 29.5 * kDeg) seen.insert({i, j});
      }
  }
  bool inside(double x, double y) const {
    for (const Pylon& p : pylons)
      if (std::hypot(x - p.x, y - p.y) < p.r) return true;
    return false;
  }
  MapQueryResult answer(const MapQuery& q) const {
    MapQueryResult m;
    m.stamp = m.query_stamp = q.stamp;
    m.map_empty = false;
    m.map_age = from_seconds(0.3);
    m.map_stamp = q.stamp - m.map_age;
    const double dx = std::cos(psi + q.alpha), dy = std::sin(psi + q.alpha);
    double nearest = -1;
    std::vector<double> near_sides;
    int far = 0;
    for (long i = cell(px - 3); i <= cell(px + 3); ++i)
      for (long j = cell(py - 3); j <= cell(py + 3); ++j) {
        const double x = (i + 0.5) * 0.1, y = (j + 0.5) * 0.1;
        const double s = (x - px) * dx + (y - py) * dy;
        const double e = std::abs(-(x - px) * dy + (y - py) * dx);
        if (s < -0.07 || s > q.d_crit + 0.07 || e > q.radius + 0.07) continue;
        ++m.cells;
        const bool known = seen.count({i, j}) > 0;
        if (s + 0.05 > q.unknown_from) ++far;
        if (!known) {
          if (s + 0.05 > q.unknown_from) ++m.unknown;
          continue;
        }
        if (inside(x, y)) {
          ++m.occupied;
          if (nearest < 0 || s < nearest) nearest = std::max(0.0, s - 0.05);
          near_sides.push_back(std::max(0.0, s - 0.05));
        }
      }
    m.nearest_distance = std::max(0.0, nearest);
    std::sort(near_sides.begin(), near_sides.end());
    const auto k = static_cast<std::size_t>(std::max(1, q.min_cells));
    if (near_sides.size() >= k) m.block_distance = near_sides[k - 1];
    m.hit_rate = m.cells ? static_cast<double>(m.occupied) / m.cells : 1.0;
    m.unknown_rate = far ? static_cast<double>(m.unknown) / far : 0.0;
    return m;
  }
  double clearance() const {
    double d = 1e9;
    for (const Pylon& p : pylons) d = std::min(d, std::hypot(px - p.x, py - p.y) - p.r);
    return d;
  }
};

struct LookFlight {
  double min_clearance = 1e9, final_x = 0, final_y = 0;
  std::optional<double> cross_y;  ///< where it first got 2.25 m forward
  int moved_blind = 0;            ///< ticks that moved the drone towards cells never seen
  int sideways = 0;               ///< ticks with a sideways or backward velocity
  std::vector<std::string> states;
};

LookFlight fly_look_first(SeeingWorld world, double seconds, dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"mode", "look_first"}, {"check", "corridor"}};
  for (auto& [k, v] : extra) p[k] = v;
  auto r = NodeRunner::of<dfg::controller::Controller>(p);
  r.answer<MapQuery, MapQueryResult>(
      "map",
      [&world](const MapQuery& q) -> std::optional<MapQueryResult> { return world.answer(q); });
  LookFlight f;
  const int n = static_cast<int>(std::lround(seconds / 0.1));
  for (int k = 1; k <= n; ++k) {
    world.look();
    r.push("pose", heading_pose(tick(k) - 1, world.px, world.py, world.psi));
    r.advance_to(tick(k));
    auto c = r.last<VelocityCommand>("cmd");
    if (c->vy != 0 || c->vx < 0) ++f.sideways;
    const double dx = std::cos(world.psi), dy = std::sin(world.psi);
    if (c->vx > 0) {
      // the cell 0.5 m ahead of the body's centre line must have been seen
      const double ax = world.px + 0.5 * dx, ay = world.py + 0.5 * dy;
      if (!world.seen.count({SeeingWorld::cell(ax), SeeingWorld::cell(ay)})) ++f.moved_blind;
    }
    world.px += c->vx * dx * 0.1;  // flown exactly as commanded
    world.py += c->vx * dy * 0.1;
    world.psi += c->yaw_rate * 0.1;
    f.min_clearance = std::min(f.min_clearance, world.clearance());
    if (!f.cross_y && world.px >= 2.25) f.cross_y = world.py;
  }
  f.final_x = world.px;
  f.final_y = world.py;
  f.states = state_names(r);
  return f;
}
}  // namespace

TEST(LookFirst, FreeAheadFliesForwardWithTheBaselineMotionAndAsksWhatItSees) {
  auto r = look_first();
  ScriptedMap map;
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(3));
  ASSERT_EQ(map.queries.size(), 3u) << "one check every tick, no baseline-then-step cycle";
  EXPECT_TRUE(map.queries[0].unknown_is_unsafe) << "unknown space is unsafe in look_first";
  EXPECT_DOUBLE_EQ(map.queries[0].unknown_from, 0.9);
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 0, 0}));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_DOUBLE_EQ(cmd_at(cmds, 1).vx, 0.5);
  EXPECT_DOUBLE_EQ(cmd_at(cmds, 1).vy, 0.0);
  EXPECT_DOUBLE_EQ(cmd_at(cmds, 1).vz, 0.5) << "the baseline motion's first quarter";
  EXPECT_DOUBLE_EQ(cmd_at(cmds, 1).yaw_rate, 0.0);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "forward");
  // without cruise_baseline the altitude holds while flying
  auto flat = look_first({{"cruise_baseline", false}});
  ScriptedMap m2;
  m2.attach(flat);
  flat.push("pose", heading_pose(0, 0, 0, 0));
  flat.advance_to(tick(1));
  EXPECT_DOUBLE_EQ(flat.last<VelocityCommand>("cmd")->vz, 0.0);
}

TEST(LookFirst, NoPoseNoHeadingHovers) {
  auto r = look_first();
  ScriptedMap map;
  map.attach(r);
  r.advance_to(tick(5));
  EXPECT_TRUE(map.queries.empty());
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "waiting_for_pose");
}

TEST(LookFirst, AnObstacleAheadTurnsTowardsTheNextHeadingWithoutMovingThere) {
  auto r = look_first({{"check", "corridor"}});
  ScriptedMap map;
  Reply unknown_there = corridor_reply(0);
  unknown_there.unknown_rate = 0.8;
  map.script = {corridor_reply(5), unknown_there};  // ahead: obstacle; +30: not seen yet
  map.fallback = corridor_reply(0);
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(1));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 30})) << "screened, the tie side first";
  auto c = r.last<VelocityCommand>("cmd");
  EXPECT_DOUBLE_EQ(c->vx, 0.0);
  EXPECT_DOUBLE_EQ(c->vy, 0.0);
  EXPECT_NEAR(c->yaw_rate, 45 * kDeg, 1e-9) << "2/s x 30 deg, capped at 45 deg/s";
  EXPECT_EQ(r.last<ControllerState>("state")->state, "turning");
  // turning: the heading it turns to is checked on the way (unknown there: it turns on)
  r.push("pose", heading_pose(tick(1), 0, 0, 10 * kDeg));
  r.advance_to(tick(2));
  ASSERT_EQ(map.queries.size(), 3u);
  EXPECT_NEAR(map.queries[2].alpha, 20 * kDeg, 1e-9);
  EXPECT_NEAR(r.last<VelocityCommand>("cmd")->yaw_rate, 40 * kDeg, 1e-9);
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);
  // facing it: checked straight ahead (alpha = what is left of the turn), free: flies there
  r.push("pose", heading_pose(tick(2), 0, 0, 28 * kDeg));
  r.advance_to(tick(3));
  ASSERT_EQ(map.queries.size(), 4u);
  EXPECT_NEAR(map.queries[3].alpha, 2 * kDeg, 1e-9);
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "detour_left");
  EXPECT_NE(r.outputs<ControllerState>("state")[0]->reason.find("obstacle"), std::string::npos);
}

TEST(LookFirst, AHeadingFoundBlockedDuringTheTurnIsGivenUpAtOnce) {
  auto r = look_first({{"check", "corridor"}});
  ScriptedMap map;
  Reply unknown_there = corridor_reply(0);
  unknown_there.unknown_rate = 0.8;
  // ahead blocked; +30 unknown (turn there); on the way +30 turns out blocked; -30 unknown
  map.script = {corridor_reply(5), unknown_there, corridor_reply(5), unknown_there};
  map.fallback = unknown_there;
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(1));
  EXPECT_GT(r.last<VelocityCommand>("cmd")->yaw_rate, 0.0);
  r.push("pose", heading_pose(tick(1), 0, 0, 10 * kDeg));
  r.advance_to(tick(2));
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 30, 20, -40})) << "-30 off the goal";
  EXPECT_LT(r.last<VelocityCommand>("cmd")->yaw_rate, 0.0) << "turning the other way now";
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);
}

TEST(LookFirst, UnexploredAheadIsLookedAtThenCountsAsBlocked) {
  auto r = look_first({{"look_s", 1.0}});
  ScriptedMap map;
  Reply unknown = free_();
  unknown.unknown_rate = 0.5;
  map.fallback = unknown;
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(10));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  for (int k = 1; k <= 10; ++k) {
    EXPECT_DOUBLE_EQ(cmd_at(cmds, k).vx, 0.0) << k;
    EXPECT_DOUBLE_EQ(cmd_at(cmds, k).yaw_rate, 0.0) << k;
  }
  EXPECT_DOUBLE_EQ(cmd_at(cmds, 1).vz, 0.5) << "looking: the baseline motion gives parallax";
  EXPECT_EQ(r.last<ControllerState>("state")->state, "looking");
  r.advance_to(tick(11));  // 1 s of looking is over: the way ahead counts as blocked
  EXPECT_EQ(r.last<ControllerState>("state")->state, "turning");
  EXPECT_GT(r.last<VelocityCommand>("cmd")->yaw_rate, 0.0);
  EXPECT_EQ(map.alphas_deg().back(), 30);
}

TEST(LookFirst, HeadingsTheMapKnowsBlockedAreSkippedAndNoneLeftIsTrapped) {
  auto r = look_first({{"hold_s", 0.5}, {"max_turn_deg", 60.0}});
  ScriptedMap map;
  map.fallback = blocked(0.5);
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(1));
  // ahead, then screened +30, -30, +60, -60: all known blocked
  EXPECT_EQ(map.alphas_deg(), (std::vector<double>{0, 30, -30, 60, -60}));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover || r.last<VelocityCommand>("cmd")->vx == 0);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "trapped");
  EXPECT_EQ(r.last<ControllerState>("state")->level, Level::kAlert);
  r.advance_to(tick(5));
  EXPECT_EQ(map.queries.size(), 5u) << "hovering for hold_s";
  r.advance_to(tick(6));
  EXPECT_EQ(map.queries.size(), 10u) << "then all over again";
}

TEST(LookFirst, FailSafesHoverAndOnlyAStaleOrLostMapGetsTheBaselineMotion) {
  auto r = look_first();
  ScriptedMap map;
  map.script = {no_reply()};
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(5));
  auto cmds = r.outputs<VelocityCommand>("cmd");
  for (int k = 1; k <= 5; ++k) EXPECT_TRUE(cmd_at(cmds, k).hover) << k;
  EXPECT_EQ(r.last<ControllerState>("state")->state, "hover_failsafe");
  EXPECT_EQ(map.queries.size(), 1u) << "asks again after hold_s";
  // a map that lost its clouds (its ground process restarted): hover, baseline motion for the
  // key images of the new map, no forward motion until it has seen the way
  auto lost = look_first();
  ScriptedMap m2;
  Reply empty;
  empty.empty = true;
  m2.script = {free_(), empty};
  m2.fallback = empty;
  m2.attach(lost);
  lost.push("pose", heading_pose(0, 0, 0, 0));
  lost.advance_to(tick(1));
  EXPECT_DOUBLE_EQ(lost.last<VelocityCommand>("cmd")->vx, 0.5);
  lost.advance_to(tick(30));
  auto c2 = lost.outputs<VelocityCommand>("cmd");
  for (int k = 2; k <= 30; ++k) EXPECT_DOUBLE_EQ(cmd_at(c2, k).vx, 0.0) << k;
  EXPECT_NE(cmd_at(c2, 2).vz, 0.0) << "the baseline motion";
  EXPECT_EQ(lost.counter("failsafe_map_lost"), 3) << "asked once per hold_s";
}

TEST(LookFirst, OperatorLandHaltsAndTakeOffResumes) {
  auto r = look_first();
  ScriptedMap map;
  map.attach(r);
  r.push("pose", heading_pose(0, 0, 0, 0));
  r.advance_to(tick(2));
  VelocityCommand land;
  land.stamp = tick(2);
  land.action = VelocityCommand::Action::kLand;
  r.push("operator_cmd", land);
  r.advance_to(tick(4));
  EXPECT_TRUE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "halted");
  VelocityCommand up = land;
  up.stamp = tick(4);
  up.action = VelocityCommand::Action::kTakeOff;
  r.push("operator_cmd", up);
  r.advance_to(tick(5));
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.5);
}

TEST(LookFirstClosedLoop, PassesAPylonOnlyEverFlyingWhereItHasLooked) {
  SeeingWorld w;
  w.pylons = {{2.3, 0.0, 0.3}};
  const LookFlight f = fly_look_first(w, 40.0);
  EXPECT_GT(f.final_x, 3.0) << "got past the pylon";
  EXPECT_EQ(f.moved_blind, 0);
  EXPECT_EQ(f.sideways, 0) << "only forward, along the camera";
  // the corridor's radius 0.35 m keeps the body's centre that far from what it has seen
  EXPECT_GT(f.min_clearance, 0.3);
  EXPECT_NE(std::find(f.states.begin(), f.states.end(), "turning"), f.states.end());
  EXPECT_NE(std::find(f.states.begin(), f.states.end(), "forward"), f.states.end())
      << "back on the goal heading after the detour";
}

TEST(LookFirstClosedLoop, FliesThroughAGapItFitsThroughAndRoundAWallItDoesNot) {
  // a wall 2.25 m ahead of 0.1 m pylons side by side, on the cells' centres, with a 1 m gap
  // (between the pylons' surfaces) in front of the drone
  auto wall = [](double half_gap) {
    SeeingWorld w;
    for (int k = -40; k < 40; ++k) {
      const double y = (k + 0.5) * 0.1;
      if (std::abs(y) > half_gap) w.pylons.push_back({2.25, y, 0.05});
    }
    return w;
  };
  const SeeingWorld gap = wall(0.5);
  const LookFlight through = fly_look_first(gap, 20.0);
  EXPECT_GT(through.final_x, 3.0);
  EXPECT_LT(std::abs(through.final_y), 0.3) << "straight through";
  EXPECT_GT(through.min_clearance, 0.25);
  // a 0.6 m gap, too narrow for the corridor (0.7 m across): it goes round the 8 m wall's end
  // (or stays in front of it), never touching it
  const SeeingWorld narrow = wall(0.3);
  const LookFlight stuck = fly_look_first(narrow, 30.0);
  if (stuck.cross_y) {
    EXPECT_GT(std::abs(*stuck.cross_y), 4.0) << "round the end, not through";
  }
  EXPECT_GT(stuck.min_clearance, 0.25);
  EXPECT_EQ(stuck.moved_blind, 0);
}

// ---------------------------------------------------------------- deadlines (issue: DDS QoS)

// A pose edge with a deadline (graph file: `deadline: 0.2`): while poses keep coming the flight
// goes on; when they stop for longer than the deadline the controller hovers (fail-safe,
// counted once per gap), and it flies again once they are back.
TEST(Deadline, LatePosesHoverUntilTheyAreBack) {
  auto r = autonomous();
  r.set_deadline("pose", from_seconds(0.2));
  ScriptedMap map;
  map.script = {free_(), free_(), free_(), free_()};
  map.attach(r);
  auto poses_until = [&](int k_end) {
    while (r.now() < tick(k_end)) {
      r.push("pose", pose_at(r.now(), 0, 0, 0));
      r.advance(from_seconds(0.05));
    }
  };
  poses_until(kFirstDecision + 2);
  EXPECT_FALSE(r.last<VelocityCommand>("cmd")->hover) << "flying forward with poses";
  r.advance_to(tick(kFirstDecision + 8));  // 0.6 s without a pose
  auto cmds = r.outputs<VelocityCommand>("cmd");
  EXPECT_TRUE(cmd_at(cmds, kFirstDecision + 8).hover);
  EXPECT_EQ(r.last<ControllerState>("state")->state, "hover_failsafe");
  EXPECT_NE(r.last<ControllerState>("state")->reason.find("deadline"), std::string::npos);
  EXPECT_EQ(r.counter("deadline_missed_pose"), 1) << "one gap, counted once";
  EXPECT_GE(r.counter("failsafe_pose_late"), 3);
  poses_until(kFirstDecision + 40);
  EXPECT_FALSE(r.last<VelocityCommand>("cmd")->hover) << "flying again once poses are back";
  EXPECT_EQ(r.counter("deadline_missed_pose"), 1);
}

TEST(Deadline, WithoutADeadlineMissingPosesChangeNothing) {
  auto r = autonomous();
  ScriptedMap map;
  map.script = {free_()};
  map.attach(r);
  r.advance_to(tick(kFirstDecision + 2));  // no pose at all, no deadline: the thesis' controller
  EXPECT_FALSE(r.last<VelocityCommand>("cmd")->hover);
  EXPECT_EQ(r.counter("failsafe_pose_late"), 0);
}
