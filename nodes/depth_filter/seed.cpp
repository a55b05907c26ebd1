#include "seed.hpp"

#include <cmath>

namespace dfg::depth_filter {

SeedState SeedState::prior(double mu0, double rho_range) {
  SeedState s;
  s.mu = mu0;
  s.rho_range = rho_range;
  s.sigma2 = rho_range * rho_range / 36.0;
  return s;
}

double SeedState::sigma() const { return std::sqrt(sigma2); }

double SeedState::relative_sigma() const { return mu > 0 ? sigma() / mu : INFINITY; }

bool update(SeedState& s, double x, double tau2) {
  if (!std::isfinite(x) || !std::isfinite(tau2) || tau2 <= 0 || s.sigma2 <= 0 || s.rho_range <= 0)
    return false;
  // Likelihood of x under the inlier case, with rho integrated out: N(x | mu, sigma2 + tau2).
  const double var = s.sigma2 + tau2;
  const double dx = x - s.mu;
  const double n = std::exp(-0.5 * dx * dx / var) / std::sqrt(2.0 * M_PI * var);
  // Posterior of rho in the inlier case: the product of two Gaussians.
  const double s2 = 1.0 / (1.0 / s.sigma2 + 1.0 / tau2);
  const double m = s2 * (s.mu / s.sigma2 + x / tau2);
  // Weights of the two cases: inlier (pi's mean times the likelihood) and outlier (uniform).
  const double ab = s.a + s.b;
  double c1 = s.a / ab * n;
  double c2 = s.b / ab / s.rho_range;
  const double norm = c1 + c2;
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  c1 /= norm;
  c2 /= norm;
  // First and second moments of pi under the mixture, matched by the new Beta.
  const double f = c1 * (s.a + 1.0) / (ab + 1.0) + c2 * s.a / (ab + 1.0);
  const double e = c1 * (s.a + 1.0) * (s.a + 2.0) / ((ab + 1.0) * (ab + 2.0)) +
                   c2 * s.a * (s.a + 1.0) / ((ab + 1.0) * (ab + 2.0));
  // Mean and variance of rho under the mixture, matched by the new Gaussian.
  const double mu_new = c1 * m + c2 * s.mu;
  const double sigma2_new = c1 * (s2 + m * m) + c2 * (s.sigma2 + s.mu * s.mu) - mu_new * mu_new;
  const double a_new = (e - f) / (f - e / f);
  const double b_new = a_new * (1.0 - f) / f;
  if (!std::isfinite(mu_new) || !(sigma2_new > 0) || !std::isfinite(sigma2_new) || !(a_new > 0) ||
      !(b_new > 0) || !std::isfinite(a_new) || !std::isfinite(b_new))
    return false;
  s.mu = mu_new;
  s.sigma2 = sigma2_new;
  s.a = a_new;
  s.b = b_new;
  ++s.observations;
  return true;
}

void record_miss(SeedState& s) {
  s.b += 1.0;
  ++s.misses;
}

}  // namespace dfg::depth_filter
