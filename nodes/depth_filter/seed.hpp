#pragma once
// One depth seed of the filter: the Gaussian x Beta posterior of Vogiatzis & Hernandez (2011)
// over the inverse range rho = 1/d of one reference pixel (d along the pixel's unit bearing) and
// the probability that a measurement of it is an inlier.
//
//   p(rho, pi | x_1..n) ~ N(rho | mu, sigma2) * Beta(pi | a, b)
//
// A measurement x is either an inlier, x ~ N(rho, tau2), with probability pi, or an outlier,
// uniform over [0, rho_range], with probability 1 - pi. The exact posterior after one more
// measurement is a mixture of the two cases; the update below replaces it by the Gaussian x Beta
// with the same first and second moments (the paper's parametric approximation, as SVO does it).
// Inverse range rather than range: a measurement's error is close to Gaussian in inverse range,
// and far points (rho near 0) stay representable.

namespace dfg::depth_filter {

struct SeedState {
  double mu = 0;          ///< mean inverse range (1/m)
  double sigma2 = 0;      ///< variance of the inverse range
  double a = 10, b = 10;  ///< Beta parameters: a / (a + b) is the expected inlier probability
  double rho_range = 0;   ///< width of the outlier model's uniform density (1/m): 1 / min range
  int observations = 0;   ///< measurements folded in by update()
  int misses = 0;         ///< searches that found no match (record_miss)

  /// A seed whose prior spans [0, rho_range] (mean `mu0`, sigma = rho_range / 6, as SVO).
  static SeedState prior(double mu0, double rho_range);

  double inlier_probability() const { return a / (a + b); }
  double sigma() const;
  /// sigma / mu: the relative standard deviation of the range (to first order).
  double relative_sigma() const;
};

/// Folds one measurement x (inverse range) with variance tau2 into the seed. Returns false and
/// leaves the seed unchanged when the update is degenerate (non-finite inputs or result, a
/// non-positive variance): the caller treats that seed as diverged.
bool update(SeedState& s, double x, double tau2);

/// A search that found no match: evidence that the seed's pixel is occluded or not a stable
/// point (b grows by one, as in SVO).
void record_miss(SeedState& s);

}  // namespace dfg::depth_filter
