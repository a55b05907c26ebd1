// The real drones' shared take-off / land / hover rules, without a drone.
#include "dfg_drivers/flight_policy.hpp"

#include <gtest/gtest.h>

#include <limits>

using dfg::drivers::FlightPolicy;
using O = FlightPolicy::Outcome;
using A = dfg::msg::VelocityCommand::Action;

namespace {
dfg::msg::VelocityCommand cmd(A a = A::kNone, double vx = 0) {
  dfg::msg::VelocityCommand c;
  c.action = a;
  c.vx = vx;
  return c;
}
constexpr dfg::Nanos kMs = 1000000;
}  // namespace

TEST(FlightPolicy, ACommandIsFlownWhileFreshAndStalenessIsReportedOncePerStretch) {
  FlightPolicy p({500 * kMs, 15});
  EXPECT_FALSE(p.fresh(0)) << "no command yet: hover";
  EXPECT_FALSE(p.became_stale(0)) << "nothing to report before the first command";
  EXPECT_EQ(p.on_command(cmd(A::kNone, 0.3), 1000 * kMs, true), O::kNone);
  EXPECT_TRUE(p.fresh(1500 * kMs));
  EXPECT_DOUBLE_EQ(p.command().vx, 0.3);
  EXPECT_FALSE(p.became_stale(1500 * kMs));
  EXPECT_FALSE(p.fresh(1501 * kMs));
  EXPECT_TRUE(p.became_stale(1501 * kMs));
  EXPECT_FALSE(p.became_stale(1600 * kMs)) << "once per stale stretch";
  p.on_command(cmd(), 2000 * kMs, true);
  EXPECT_FALSE(p.became_stale(2100 * kMs));
  EXPECT_TRUE(p.became_stale(2600 * kMs)) << "a new stretch is reported again";
}

TEST(FlightPolicy, NanCommandsAreDroppedWhole) {
  FlightPolicy p({500 * kMs, 15});
  p.on_command(cmd(A::kNone, 0.2), 0, true);
  auto c = cmd(A::kLand, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(p.on_command(c, 100 * kMs, true), O::kDroppedNan);
  EXPECT_STREQ(FlightPolicy::counter(O::kDroppedNan), "dropped_nan_command");
  EXPECT_DOUBLE_EQ(p.command().vx, 0.2) << "the previous command stays current";
  EXPECT_FALSE(p.fresh(501 * kMs)) << "and its age is not renewed by the dropped one";
  c = cmd(A::kNone);
  c.yaw_rate = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.on_command(c, 100 * kMs, true), O::kDroppedNan);
}

TEST(FlightPolicy, TakeOffNeedsALinkAndABatteryThatNeverLanded) {
  FlightPolicy p({500 * kMs, 15});
  EXPECT_EQ(p.on_command(cmd(A::kTakeOff), 0, false), O::kDroppedNotConnected);
  EXPECT_EQ(p.on_command(cmd(A::kTakeOff), 0, true), O::kTakeOff);
  EXPECT_FALSE(p.battery_says_land(15));
  EXPECT_TRUE(p.battery_says_land(14));
  EXPECT_FALSE(p.battery_says_land(10)) << "land once";
  EXPECT_TRUE(p.battery_landed());
  EXPECT_EQ(p.on_command(cmd(A::kTakeOff), 0, true), O::kTakeOffRefusedBattery);
  EXPECT_EQ(p.on_command(cmd(A::kLand), 0, false), O::kLand);
  EXPECT_EQ(p.on_command(cmd(A::kEmergency), 0, false), O::kEmergency);
  EXPECT_STREQ(FlightPolicy::counter(O::kTakeOffRefusedBattery), "takeoff_refused_battery");
}

TEST(FlightPolicy, ZeroBatteryThresholdNeverLands) {
  FlightPolicy p({500 * kMs, 0});
  EXPECT_FALSE(p.battery_says_land(0));
  EXPECT_FALSE(p.battery_says_land(-5));
  EXPECT_EQ(p.on_command(cmd(A::kTakeOff), 0, true), O::kTakeOff);
}
