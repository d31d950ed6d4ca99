// Mann-Whitney U, Holm and ranks (see stats.hpp for the references).
//
// The exact null distribution of U for sizes (n1, n2) is the coefficient list
// of the Gaussian binomial coefficient [n1 + n2 choose n1]_q, built as the
// product over i = 1..n1 of (1 - q^(n2 + i)) / (1 - q^i); every partial
// product is itself a Gaussian binomial, so all intermediate values are exact
// integers (at most C(40, 20) ~ 1.4e11 < 2^53 for the sizes used here).
#include <noisebench/reports/stats.hpp>

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace noisebench::reports {

std::string to_string(MannWhitneyMethod m) { return m == MannWhitneyMethod::exact ? "exact" : "normal approximation"; }

std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> ranks(v.size());
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i + 1;
    while (j < order.size() && v[order[j]] == v[order[i]]) ++j;
    // Positions i..j-1 hold equal values: each gets the mean rank (i+1 + j)/2.
    const double r = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = r;
    i = j;
  }
  return ranks;
}

double mann_whitney_exact_p(double u, std::size_t n1, std::size_t n2) {
  if (n1 == 0 || n2 == 0) return 1.0;
  const std::size_t umax = n1 * n2;
  std::vector<double> c(umax + 1, 0.0);
  c[0] = 1.0;
  for (std::size_t i = 1; i <= n1; ++i) {
    const std::size_t up = n2 + i;  // multiply by (1 - q^up)
    for (std::size_t j = umax; j >= up && j <= umax; --j) c[j] -= c[j - up];
    for (std::size_t j = i; j <= umax; ++j) c[j] += c[j - i];  // divide by (1 - q^i)
  }
  const double total = std::accumulate(c.begin(), c.end(), 0.0);
  const auto k = static_cast<std::size_t>(std::llround(std::clamp(u, 0.0, static_cast<double>(umax))));
  double lower = 0, upper = 0;
  for (std::size_t j = 0; j <= umax; ++j) {
    if (j <= k) lower += c[j];
    if (j >= k) upper += c[j];
  }
  return std::min(1.0, 2.0 * std::min(lower, upper) / total);
}

MannWhitneyResult mann_whitney(const std::vector<double>& x, const std::vector<double>& y, MannWhitneyMode mode) {
  MannWhitneyResult r;
  for (double v : x) {
    if (!std::isfinite(v)) throw std::invalid_argument("mann_whitney: values must be finite");
  }
  for (double v : y) {
    if (!std::isfinite(v)) throw std::invalid_argument("mann_whitney: values must be finite");
  }
  const std::size_t n1 = x.size(), n2 = y.size();
  if (n1 == 0 || n2 == 0) return r;
  std::vector<double> pooled(x);
  pooled.insert(pooled.end(), y.begin(), y.end());
  const std::vector<double> ranks = average_ranks(pooled);
  double r1 = 0;
  for (std::size_t i = 0; i < n1; ++i) r1 += ranks[i];
  const double dn1 = static_cast<double>(n1), dn2 = static_cast<double>(n2);
  r.u = r1 - dn1 * (dn1 + 1) / 2;

  // Tie groups: sum over groups of t^3 - t.
  std::vector<double> sorted(pooled);
  std::sort(sorted.begin(), sorted.end());
  double tie_sum = 0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const double t = static_cast<double>(j - i);
    tie_sum += t * t * t - t;
    i = j;
  }
  r.ties = tie_sum > 0;

  if (mode == MannWhitneyMode::exact && r.ties) {
    throw std::invalid_argument("mann_whitney: the exact test needs samples without ties");
  }
  const bool small = n1 <= kExactLimit && n2 <= kExactLimit;
  if (mode == MannWhitneyMode::exact || (mode == MannWhitneyMode::automatic && !r.ties && small)) {
    r.method = MannWhitneyMethod::exact;
    r.p = mann_whitney_exact_p(r.u, n1, n2);
    return r;
  }
  r.method = MannWhitneyMethod::normal;
  const double n = dn1 + dn2;
  const double mu = dn1 * dn2 / 2;
  const double var = dn1 * dn2 / 12 * ((n + 1) - tie_sum / (n * (n - 1)));
  if (!(var > 0)) {
    r.p = 1.0;  // every value equal: no evidence either way
    return r;
  }
  const double u_big = std::max(r.u, dn1 * dn2 - r.u);
  const double z = (u_big - mu - 0.5) / std::sqrt(var);
  const boost::math::normal_distribution<double> normal;
  r.p = std::clamp(2.0 * boost::math::cdf(boost::math::complement(normal, z)), 0.0, 1.0);
  return r;
}

std::vector<double> holm(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m);
  double running = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double a = std::min(1.0, static_cast<double>(m - k) * p[order[k]]);
    running = std::max(running, a);  // step-down: never below an earlier adjusted value
    adj[order[k]] = running;
  }
  return adj;
}

}  // namespace noisebench::reports
