// The Gaussian x Beta update on its own: consistent measurements make a seed converge on their
// value with a growing inlier probability; outliers lower it and barely move the mean.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "seed.hpp"

using dfg::depth_filter::record_miss;
using dfg::depth_filter::SeedState;
using dfg::depth_filter::update;

TEST(Seed, ConvergesOnConsistentMeasurements) {
  SeedState s = SeedState::prior(1.0 / 3.0, 2.0);  // prior mean 3 m, rho in [0, 2]
  const double truth = 1.0 / 2.0;                  // the point is at 2 m
  const double tau = 0.01;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, tau);
  const double sigma0 = s.sigma();
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(update(s, truth + noise(rng), tau * tau));
  EXPECT_NEAR(s.mu, truth, 3 * tau / std::sqrt(30.0) + 1e-3);
  EXPECT_LT(s.sigma(), 0.1 * sigma0);
  EXPECT_LT(s.sigma(), 2 * tau / std::sqrt(30.0));
  EXPECT_GT(s.inlier_probability(), 0.75);  // from a = b = 10: (10 + 30) / 50
  EXPECT_EQ(s.observations, 30);
}

TEST(Seed, OutliersLowerTheInlierProbabilityAndBarelyMoveTheMean) {
  SeedState s = SeedState::prior(1.0 / 3.0, 2.0);
  const double truth = 0.5, tau = 0.01;
  for (int i = 0; i < 15; ++i) ASSERT_TRUE(update(s, truth, tau * tau));
  const double pi_before = s.inlier_probability();
  const double mu_before = s.mu;
  // measurements far from the seed (uniform-looking): the outlier branch explains them
  const double outliers[] = {1.7, 0.1, 1.3, 0.05, 1.9, 0.9, 1.5, 0.2, 1.1, 1.8};
  for (double x : outliers) ASSERT_TRUE(update(s, x, tau * tau));
  EXPECT_LT(s.inlier_probability(), pi_before - 0.12);  // each outlier adds about 1 to b
  EXPECT_NEAR(s.mu, mu_before, 0.01);
}

TEST(Seed, OnlyOutliersDriveTheInlierProbabilityDown) {
  SeedState s = SeedState::prior(1.0 / 3.0, 2.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 2.0);
  for (int i = 0; i < 60; ++i) update(s, uni(rng), 1e-4);
  EXPECT_LT(s.inlier_probability(), 0.3) << "random measurements are no evidence of a surface";
}

TEST(Seed, MissesLowerTheInlierProbability) {
  SeedState s = SeedState::prior(0.5, 2.0);
  const double pi0 = s.inlier_probability();
  for (int i = 0; i < 10; ++i) record_miss(s);
  EXPECT_LT(s.inlier_probability(), pi0 - 0.15);
  EXPECT_EQ(s.misses, 10);
  EXPECT_EQ(s.observations, 0);
}

TEST(Seed, DegenerateMeasurementsAreRefusedAndLeaveTheSeedAlone) {
  SeedState s = SeedState::prior(0.5, 2.0);
  const SeedState before = s;
  EXPECT_FALSE(update(s, NAN, 1e-4));
  EXPECT_FALSE(update(s, 0.5, 0.0));
  EXPECT_FALSE(update(s, 0.5, INFINITY));
  EXPECT_EQ(s.mu, before.mu);
  EXPECT_EQ(s.sigma2, before.sigma2);
  EXPECT_EQ(s.observations, 0);
}
