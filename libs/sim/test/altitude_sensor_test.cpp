// The simulated ultrasonic altimeter (libs/sim/altitude_sensor): it measures the altitude above
// whatever is below the drone, the floor or a box's top, tilt-compensated, within its range, with
// its noise and dropout rate.
#include <gtest/gtest.h>

#include <cmath>

#include "dfg_sim/altitude_sensor.hpp"
#include "dfg_sim/scene_loader.hpp"

using namespace dfg::sim;

namespace {

// A floor, and a 0.6 m high box of 1 x 1 m centred at x = 3.
Scene floor_and_box() {
  return load_scene_text(R"(
scene: altimeter
objects:
  - {name: floor, type: ground, texture: {kind: noise}}
  - {name: box, type: box, position: [3, 0, 0], size: [1.0, 1.0, 0.6], texture: {kind: noise}}
)",
                         "altimeter", ".", SceneTextures::kSkip);
}

AltitudeSensorSettings exact() {
  AltitudeSensorSettings s;
  s.noise = 0;
  s.dropout = 0;
  s.beam_half_angle = 0;
  return s;
}

}  // namespace

TEST(AltitudeSensor, MeasuresTheFloorAndABoxTopBelowTheDrone) {
  const Scene scene = floor_and_box();
  AltitudeSensor sonar(exact(), 1);
  const Mat3 level = rot_zyx(0, 0, 0);
  auto over_floor = sonar.measure(scene, {0, 0, 1.5}, level, 0);
  ASSERT_TRUE(over_floor);
  EXPECT_NEAR(*over_floor, 1.5, 1e-3);
  auto over_box = sonar.measure(scene, {3, 0, 1.5}, level, 0);
  ASSERT_TRUE(over_box);
  EXPECT_NEAR(*over_box, 0.9, 1e-3);  // the top is at 0.6 m
}

TEST(AltitudeSensor, ReportsTheAltitudeWhenTilted) {
  const Scene scene = floor_and_box();
  AltitudeSensor sonar(exact(), 1);
  // 15 deg of pitch and 10 of roll: the slant range is longer, the altitude the same
  auto r = sonar.measure(scene, {0, 0, 1.2}, rot_zyx(0.7, deg2rad(15), deg2rad(10)), 0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.2, 1e-3);
  EXPECT_NEAR(AltitudeSensor::range(scene, {0, 0, 1.2}, {0, 0, -1}, 0, 6), 1.2, 1e-3);
}

TEST(AltitudeSensor, TheBeamSeesAnEdgeBeforeTheAxisDoes) {
  const Scene scene = floor_and_box();
  AltitudeSensorSettings s = exact();
  s.beam_half_angle = 0.2;
  AltitudeSensor cone(s, 1), axis(exact(), 1);
  // 0.1 m short of the box's edge (x = 2.5), 1.5 m up: the axis sees the floor, the cone's edge
  // (tan 0.2 * 0.9 m = 0.18 m ahead at the box's height) sees the box top
  const Vec3 p{2.4, 0, 1.5};
  EXPECT_NEAR(*axis.measure(scene, p, rot_zyx(0, 0, 0), 0), 1.5, 1e-3);
  const double r = *cone.measure(scene, p, rot_zyx(0, 0, 0), 0);
  EXPECT_NEAR(r, 0.9 / std::cos(0.2), 1e-3);
}

TEST(AltitudeSensor, NothingOutsideItsRange) {
  const Scene scene = floor_and_box();
  AltitudeSensor sonar(exact(), 1);
  EXPECT_FALSE(sonar.measure(scene, {0, 0, 7.0}, rot_zyx(0, 0, 0), 0)) << "beyond max_range";
  EXPECT_FALSE(sonar.measure(scene, {0, 0, 0.1}, rot_zyx(0, 0, 0), 0)) << "nearer than min_range";
  EXPECT_FALSE(sonar.measure(scene, {3, 0, 0.7}, rot_zyx(0, 0, 0), 0)) << "just above the box";
  // upside down: the beam points at the sky
  EXPECT_FALSE(sonar.measure(scene, {0, 0, 1.0}, rot_zyx(0, 0, kPi), 0));
}

TEST(AltitudeSensor, NoiseAndDropoutsHaveTheirSettingsStatistics) {
  const Scene scene = floor_and_box();
  AltitudeSensorSettings s = exact();
  s.noise = 0.02;
  s.dropout = 0.1;
  AltitudeSensor sonar(s, 7);
  int missing = 0, n = 4000;
  double sum = 0, sum2 = 0;
  int got = 0;
  for (int i = 0; i < n; ++i) {
    auto r = sonar.measure(scene, {0, 0, 1.0}, rot_zyx(0, 0, 0), 0);
    if (!r) {
      ++missing;
      continue;
    }
    sum += *r - 1.0;
    sum2 += (*r - 1.0) * (*r - 1.0);
    ++got;
  }
  EXPECT_NEAR(missing / double(n), 0.1, 0.02);
  EXPECT_NEAR(sum / got, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(sum2 / got), 0.02, 0.003);
  // the same seed, the same readings
  AltitudeSensor a(s, 3), b(s, 3);
  for (int i = 0; i < 50; ++i) {
    auto ra = a.measure(scene, {0, 0, 1.0}, rot_zyx(0, 0, 0), 0);
    auto rb = b.measure(scene, {0, 0, 1.0}, rot_zyx(0, 0, 0), 0);
    ASSERT_EQ(ra.has_value(), rb.has_value());
    if (ra) {
      EXPECT_EQ(*ra, *rb);
    }
  }
}
