// The bbob functions; see bbob.hpp and docs/bbob.md. Each case follows the
// 2009 definitions with the transformation order, constants and rounding of
// COCO's C code (noted where they differ from the documents).
#include "bbob.hpp"

#include "legacy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace noisebench::bbob {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Variant {
  int base;          // the bbob function it is built on
  int seed_id;       // function id in the seed `seed_id + 10000 * instance`
  double param = 0;  // conditioning, penalty scale or Griewank-Rosenbrock factor, by base
};

/// The bbob-noisy ids on their bbob cores (COCO's suite_bbob_noisy.c).
Variant variant_of(int id) {
  if (id >= 1 && id <= 24) {
    const int seed = id == 4 ? 3 : id == 18 ? 17 : id;
    double param = 0.0;
    if (id == 7 || id == 21 || id == 22) param = 1.0;  // penalty scale
    if (id == 10) param = 1e6;                         // conditioning
    if (id == 17) param = 10.0;                        // conditioning (penalty 10)
    if (id == 18) param = 1000.0;
    if (id == 19) param = 10.0;  // Griewank-Rosenbrock factor
    return {id, seed, param};
  }
  if (id <= 103 || (id >= 107 && id <= 109)) return {1, 1, 0.0};
  if (id <= 106 || (id >= 110 && id <= 112)) return {8, 8, 0.0};
  if (id <= 115) return {7, 7, 0.0};    // no penalty inside: bbob-noisy adds its own
  if (id <= 118) return {10, 10, 1e4};  // conditioning 1e4
  if (id <= 121) return {14, 14, 0.0};
  if (id <= 124) return {17, 17, 10.0};  // conditioning 10, no penalty inside
  if (id <= 127) return {19, 19, 1.0};   // factor 1 instead of 10
  return {21, 21, 0.0};                  // 101 peaks, no penalty inside
}

const char* const kNames[25] = {"",
                                "sphere",
                                "separable ellipsoid",
                                "separable Rastrigin",
                                "Bueche-Rastrigin",
                                "linear slope",
                                "attractive sector",
                                "step ellipsoid",
                                "Rosenbrock",
                                "rotated Rosenbrock",
                                "ellipsoid",
                                "discus",
                                "bent cigar",
                                "sharp ridge",
                                "different powers",
                                "Rastrigin",
                                "Weierstrass",
                                "Schaffers F7",
                                "Schaffers F7, ill-conditioned",
                                "composite Griewank-Rosenbrock",
                                "Schwefel x sin(x)",
                                "Gallagher 101 peaks",
                                "Gallagher 21 peaks",
                                "Katsuura",
                                "Lunacek bi-Rastrigin"};

/// (x - offset) style helpers, all in COCO's operation order.
inline double oscillate(double v) {
  if (v > 0.0) {
    const double t = std::log(v) / 0.1;
    return std::pow(std::exp(t + 0.49 * (std::sin(t) + std::sin(0.79 * t))), 0.1);
  }
  if (v < 0.0) {
    const double t = std::log(-v) / 0.1;
    return -std::pow(std::exp(t + 0.49 * (std::sin(0.55 * t) + std::sin(0.31 * t))), 0.1);
  }
  return 0.0;
}

inline void oscillate(Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = oscillate(v[i]);
}

/// T_asy: coefficient[i] = beta * i / (D - 1).
inline void asymmetric(Eigen::VectorXd& v, const Eigen::VectorXd& coefficient) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (v[i] > 0.0) v[i] = std::pow(v[i], 1.0 + coefficient[i] * std::sqrt(v[i]));
}

/// sum max(0, |x_i| - 5)^2
inline double box_penalty(const double* x, int n) {
  double p = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = std::abs(x[i]) - 5.0;
    if (t > 0.0) p += t * t;
  }
  return p;
}

inline double rastrigin(const Eigen::VectorXd& z) {
  double s1 = 0.0, s2 = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    s1 += std::cos(kTwoPi * z[i]);
    s2 += z[i] * z[i];
  }
  if (std::isinf(s2)) return s2;
  return 10.0 * (static_cast<double>(z.size()) - s1) + s2;
}

inline double exponent(int i, int n) { return static_cast<double>(i) / (static_cast<double>(n) - 1.0); }

/// M = R diag(base^(k / (D-1))) Q, summed over k as COCO does.
Eigen::MatrixXd sandwich(const Eigen::MatrixXd& r, double base, const Eigen::MatrixXd& q) {
  const int n = static_cast<int>(r.rows());
  Eigen::VectorXd lambda(n);
  for (int k = 0; k < n; ++k) lambda[k] = std::pow(base, exponent(k, n));
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += r(i, k) * lambda[k] * q(k, j);
      m(i, j) = s;
    }
  return m;
}

/// Indices 0..n-1 sorted by `keys` (ascending), as COCO's qsort orders them.
std::vector<int> order_of(const double* keys, int n) {
  std::vector<int> idx(static_cast<std::size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [keys](int a, int b) { return keys[a] < keys[b]; });
  return idx;
}

}  // namespace

const char* function_name(int id) noexcept {
  if (id >= 1 && id <= 24) return kNames[id];
  if (id >= 101 && id <= 130) return kNames[variant_of(id).base];
  return "";
}

std::string check(int id, int instance, int dimension, bool noisy) {
  if (noisy && (id < 101 || id > 130)) return fmt::format("function must be an integer in [101, 130], got {}", id);
  if (!noisy && (id < 1 || id > 24)) return fmt::format("function must be an integer in [1, 24], got {}", id);
  if (instance < 1 || instance > kMaxInstance)
    return fmt::format("instance must be an integer in [1, {}], got {}", kMaxInstance, instance);
  if (dimension < 2 || dimension > kMaxDimension)
    return fmt::format("dimension must be an integer in [2, {}] (every bbob function needs D >= 2), got {}",
                       kMaxDimension, dimension);
  return {};
}

Function::Function(int id, int instance, int dimension) : id_(id), instance_(instance), n_(dimension) {
  if (auto err = check(id, instance, dimension, id > 100); !err.empty()) throw std::invalid_argument(err);
  const Variant v = variant_of(id);
  base_ = v.base;
  p1_ = v.param;
  const int n = n_;
  const long seed = static_cast<long>(v.seed_id) + 10000L * instance;
  f_opt_ = legacy::f_opt(seed);
  t1_.resize(n);
  t2_.resize(n);
  t3_.resize(n);
  c1_ = Eigen::VectorXd::Zero(n);
  c2_ = Eigen::VectorXd::Zero(n);
  auto rot_r = [&] { return legacy::rotation(seed + 1000000, n); };
  auto rot_q = [&] { return legacy::rotation(seed, n); };
  auto asy = [&](double beta) {
    for (int i = 0; i < n; ++i) c1_[i] = (beta * static_cast<double>(i)) / (static_cast<double>(n) - 1.0);
  };

  shift_ = legacy::x_opt(seed, n);
  switch (base_) {
    case 1:
      break;
    case 2:
    case 10:
      if (base_ == 2) p1_ = 1e6;
      for (int i = 0; i < n; ++i) c2_[i] = i == 0 ? 1.0 : std::pow(p1_, 1.0 * exponent(i, n));
      if (base_ == 10) r_ = rot_r();
      break;
    case 3:
      asy(0.2);
      for (int i = 0; i < n; ++i)
        c2_[i] = std::pow(10.0, 0.5 * static_cast<double>(i) / (static_cast<double>(n) - 1.0));
      break;
    case 4:
      for (int i = 0; i < n; i += 2) shift_[i] = std::abs(shift_[i]);
      for (int i = 0; i < n; ++i) c2_[i] = std::pow(std::sqrt(10.0), exponent(i, n));
      break;
    case 5:
      for (int i = 0; i < n; ++i) {
        const double s = std::pow(std::sqrt(100.0), exponent(i, n));
        c2_[i] = shift_[i] > 0.0 ? s : -s;
        shift_[i] = shift_[i] < 0.0 ? -5.0 : 5.0;
      }
      break;
    case 6:
    case 13:
    case 15:
      m_ = sandwich(rot_r(), std::sqrt(10.0), rot_q());
      if (base_ == 15) {
        r_ = rot_r();
        asy(0.2);
      }
      break;
    case 7:
      r_ = rot_r();
      q_ = rot_q();
      m_.resize(n, n);
      for (int i = 0; i < n; ++i) {
        const double c = std::sqrt(std::pow(100.0 / 10.0, static_cast<double>(i) / static_cast<double>(n - 1)));
        for (int j = 0; j < n; ++j) m_(i, j) = c * q_(i, j);
      }
      for (int i = 0; i < n; ++i) c2_[i] = std::pow(100.0, exponent(i, n));
      break;
    case 8:
      shift_ *= 0.75;
      p2_ = std::max(1.0, std::sqrt(static_cast<double>(n)) / 8.0);
      break;
    case 9:
    case 19: {
      const Eigen::MatrixXd r = rot_q();
      p2_ = std::max(1.0, std::sqrt(static_cast<double>(n)) / 8.0);
      m_ = p2_ * r;
      shift_.resize(n);
      // x_opt = R^T 1 / (2 scale), where z = 1. COCO's C code gives f19
      // R^T 1 / 2 instead: the same for D <= 64 (scale 1), not the optimum beyond.
      for (int j = 0; j < n; ++j) {
        double s = 0.0;
        for (int i = 0; i < n; ++i) s += r(i, j);
        shift_[j] = s / (2.0 * p2_);
      }
      break;
    }
    case 11:
    case 14:
      r_ = rot_r();
      break;
    case 12:
      shift_ = legacy::x_opt(seed + 1000000, n);
      r_ = rot_r();
      asy(0.5);
      break;
    case 16: {
      r_ = rot_r();
      m_ = sandwich(r_, 1.0 / std::sqrt(100.0), rot_q());
      for (int k = 0; k < 12; ++k) {
        ak_[k] = std::pow(0.5, static_cast<double>(k));
        bk_[k] = std::pow(3.0, static_cast<double>(k));
        w0_ += ak_[k] * std::cos(2 * std::numbers::pi * bk_[k] * 0.5);
      }
      break;
    }
    case 17:
    case 18: {
      r_ = rot_r();
      const Eigen::MatrixXd q = rot_q();
      m_.resize(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m_(i, j) = q(i, j) * std::pow(std::sqrt(p1_), 1.0 * exponent(i, n));
      asy(0.5);
      p2_ = id <= 24 ? 10.0 : 0.0;  // penalty scale
      break;
    }
    case 20: {
      std::vector<double> u(static_cast<std::size_t>(n));
      legacy::uniform(u.data(), u.size(), seed);
      for (int i = 0; i < n; ++i) {
        c1_[i] = u[static_cast<std::size_t>(i)] < 0.5 ? -1.0 : 1.0;  // x_hat signs
        shift_[i] = c1_[i] * 0.5 * 4.2096874637;
        c2_[i] = std::pow(10.0, 0.5 * static_cast<double>(i) / (static_cast<double>(n) - 1.0));
      }
      break;
    }
    case 21:
    case 22: {
      const int peaks = base_ == 21 ? 101 : 21;
      const double max_condition = 1000.0;
      const double first_condition = base_ == 21 ? std::sqrt(1000.0) : 1000.0;
      const double b = base_ == 21 ? 10.0 : 9.8;
      const double c = base_ == 21 ? 5.0 : 4.9;
      r_ = rot_q();
      std::vector<double> u(static_cast<std::size_t>(peaks * n));
      legacy::uniform(u.data(), static_cast<std::size_t>(peaks - 1), seed);
      const std::vector<int> perm = order_of(u.data(), peaks - 1);
      std::vector<double> condition(static_cast<std::size_t>(peaks));
      heights_.resize(peaks);
      condition[0] = first_condition;
      heights_[0] = 10.0;
      for (int i = 1; i < peaks; ++i) {
        condition[static_cast<std::size_t>(i)] = std::pow(
            max_condition, static_cast<double>(perm[static_cast<std::size_t>(i - 1)]) / static_cast<double>(peaks - 2));
        heights_[i] = static_cast<double>(i - 1) / static_cast<double>(peaks - 2) * (9.1 - 1.1) + 1.1;
      }
      scales_.resize(n, peaks);
      for (int i = 0; i < peaks; ++i) {
        legacy::uniform(u.data(), static_cast<std::size_t>(n), seed + 1000L * i);
        const std::vector<int> axes = order_of(u.data(), n);
        for (int j = 0; j < n; ++j)
          scales_(j, i) =
              std::pow(condition[static_cast<std::size_t>(i)],
                       static_cast<double>(axes[static_cast<std::size_t>(j)]) / static_cast<double>(n - 1) - 0.5);
      }
      legacy::uniform(u.data(), static_cast<std::size_t>(n) * static_cast<std::size_t>(peaks), seed);
      peaks_.resize(n, peaks);
      for (int i = 0; i < n; ++i) {
        shift_[i] = 0.8 * (b * u[static_cast<std::size_t>(i)] - c);
        for (int j = 0; j < peaks; ++j) {
          double s = 0.0;
          for (int k = 0; k < n; ++k)
            s += r_(i, k) *
                 (b * u[(static_cast<std::size_t>(j) * static_cast<std::size_t>(n)) + static_cast<std::size_t>(k)] - c);
          peaks_(i, j) = j == 0 ? s * 0.8 : s;
        }
      }
      p2_ = id <= 24 ? 1.0 : 0.0;
      break;
    }
    case 23:
      m_ = sandwich(rot_r(), std::sqrt(100.0), rot_q());
      p2_ = 10.0 / std::pow(static_cast<double>(n), 1.2);
      break;
    case 24: {
      r_ = rot_r();
      q_ = rot_q();
      std::vector<double> g(static_cast<std::size_t>(n));
      legacy::gauss(g.data(), g.size(), seed);
      m_.resize(n, n);
      for (int i = 0; i < n; ++i) {
        shift_[i] = g[static_cast<std::size_t>(i)] < 0.0 ? -1.25 : 1.25;
        const double c = std::pow(std::sqrt(100.0), static_cast<double>(i) / static_cast<double>(n - 1));
        for (int j = 0; j < n; ++j) m_(i, j) = c * q_(i, j);
      }
      break;
    }
    default:
      break;
  }
  x_opt_ = shift_;
}

double Function::value(const double* x) const { return raw(x); }

double Function::raw(const double* x) const {
  const int n = n_;
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::VectorXd& t = t1_;
  Eigen::VectorXd& u = t2_;
  switch (base_) {
    case 1:
      return (xv - shift_).squaredNorm() + f_opt_;
    case 2:
    case 10: {
      if (base_ == 10) {
        u = xv - shift_;
        t.noalias() = r_ * u;
      } else {
        t = xv - shift_;
      }
      oscillate(t);
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += c2_[i] * t[i] * t[i];
      return s + f_opt_;
    }
    case 3:
      t = xv - shift_;
      oscillate(t);
      asymmetric(t, c1_);
      t.array() *= c2_.array();
      return rastrigin(t) + f_opt_;
    case 4:
      t = xv - shift_;
      oscillate(t);
      for (int i = 0; i < n; ++i) t[i] *= (t[i] > 0.0 && i % 2 == 0) ? c2_[i] * 10.0 : c2_[i];
      return (rastrigin(t) + f_opt_) + 100.0 * box_penalty(x, n);
    case 5: {
      double s = 0.0;
      for (int i = 0; i < n; ++i) {
        const double si = c2_[i];
        s += 5.0 * std::abs(si) - si * (x[i] * shift_[i] < 25.0 ? x[i] : shift_[i]);
      }
      return s + f_opt_;
    }
    case 6: {
      u = xv - shift_;
      t.noalias() = m_ * u;
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += shift_[i] * t[i] > 0.0 ? 100.0 * 100.0 * t[i] * t[i] : t[i] * t[i];
      return std::pow(oscillate(s), 0.9) + f_opt_;
    }
    case 7: {
      u = xv - shift_;
      t.noalias() = m_ * u;
      const double first = t[0];
      for (int i = 0; i < n; ++i)
        t[i] = std::abs(t[i]) > 0.5 ? std::floor(t[i] + 0.5) : std::floor(10.0 * t[i] + 0.5) / 10.0;
      u.noalias() = r_ * t;
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += c2_[i] * u[i] * u[i];
      return 0.1 * std::max(std::abs(first) * 1.0e-4, s) + p1_ * box_penalty(x, n) + f_opt_;
    }
    case 8:
    case 9:
    case 19: {
      if (base_ == 8) {
        t = p2_ * (xv - shift_);
        t.array() += 1.0;
      } else {
        t.noalias() = m_ * xv;
        t.array() += 0.5;
      }
      if (base_ == 19) {
        double s = 0.0;
        for (int i = 0; i < n - 1; ++i) {
          const double a = t[i] * t[i] - t[i + 1];
          const double b = 1.0 - t[i];
          const double v = 100.0 * a * a + b * b;
          s += v / 4000.0 - std::cos(v);
        }
        return p1_ + p1_ * s / static_cast<double>(n - 1) + f_opt_;
      }
      double s1 = 0.0, s2 = 0.0;
      for (int i = 0; i < n - 1; ++i) {
        const double a = t[i] * t[i] - t[i + 1];
        s1 += a * a;
        const double b = t[i] - 1.0;
        s2 += b * b;
      }
      return 100.0 * s1 + s2 + f_opt_;
    }
    case 11: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      oscillate(t);
      return 1.0e6 * t[0] * t[0] + t.tail(n - 1).squaredNorm() + f_opt_;
    }
    case 12: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      asymmetric(t, c1_);
      u.noalias() = r_ * t;
      return u[0] * u[0] + 1.0e6 * u.tail(n - 1).squaredNorm() + f_opt_;
    }
    case 13: {
      u = xv - shift_;
      t.noalias() = m_ * u;
      return 100.0 * std::sqrt(t.tail(n - 1).squaredNorm()) + t[0] * t[0] + f_opt_;
    }
    case 14: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += std::pow(std::abs(t[i]), 2.0 + (4.0 * i) / (static_cast<double>(n) - 1.0));
      return std::sqrt(s) + f_opt_;
    }
    case 15: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      oscillate(t);
      asymmetric(t, c1_);
      u.noalias() = m_ * t;
      return rastrigin(u) + f_opt_;
    }
    case 16: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      oscillate(t);
      u.noalias() = m_ * t;
      double s = 0.0;
      for (int i = 0; i < n; ++i) {
        const double a = kTwoPi * (u[i] + 0.5);
        for (int k = 0; k < 12; ++k) s += std::cos(a * bk_[k]) * ak_[k];
      }
      return 10.0 * std::pow(s / static_cast<double>(n) - w0_, 3.0) + f_opt_ +
             10.0 / static_cast<double>(n) * box_penalty(x, n);
    }
    case 17:
    case 18: {
      u = xv - shift_;
      t.noalias() = r_ * u;
      asymmetric(t, c1_);
      u.noalias() = m_ * t;
      double s = 0.0;
      for (int i = 0; i < n - 1; ++i) {
        const double v = u[i] * u[i] + u[i + 1] * u[i + 1];
        if (std::isinf(v)) return v;
        const double w = std::sin(50.0 * std::pow(v, 0.1));
        s += std::pow(v, 0.25) * (1.0 + w * w);
      }
      const double a = s / (static_cast<double>(n) - 1.0);
      return a * a + f_opt_ + p2_ * box_penalty(x, n);
    }
    case 20: {
      for (int i = 0; i < n; ++i) u[i] = 2.0 * (c1_[i] < 0.0 ? -x[i] : x[i]);
      t[0] = u[0];
      for (int i = 1; i < n; ++i) t[i] = u[i] + 0.25 * (u[i - 1] - 2.0 * std::abs(shift_[i - 1]));
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::abs(shift_[i]);
        t[i] = 100.0 * (c2_[i] * (t[i] - a) - (-a));
      }
      double pen = 0.0, s = 0.0;
      for (int i = 0; i < n; ++i) {
        const double a = std::abs(t[i]) - 500.0;
        if (a > 0.0) pen += a * a;
        s += t[i] * std::sin(std::sqrt(std::abs(t[i])));
      }
      return 0.01 * (pen + 418.9828872724339 - s / static_cast<double>(n)) + f_opt_;
    }
    case 21:
    case 22: {
      t.noalias() = r_ * xv;
      const double fac = -0.5 / static_cast<double>(n);
      double best = 0.0;
      for (Eigen::Index j = 0; j < peaks_.cols(); ++j) {
        const double d = (scales_.col(j).array() * (t - peaks_.col(j)).array().square()).sum();
        best = std::max(best, heights_[j] * std::exp(fac * d));
      }
      const double f = oscillate(10.0 - best);
      return f * f + p2_ * box_penalty(x, n) + f_opt_;
    }
    case 23: {
      u = xv - shift_;
      t.noalias() = m_ * u;
      double prod = 1.0;
      for (int i = 0; i < n; ++i) {
        double s = 0.0;
        double p = 1.0;
        for (int j = 1; j < 33; ++j) {
          p *= 2.0;
          const double a = p * t[i];
          s += std::abs(a - std::floor(a + 0.5)) / p;
        }
        prod *= std::pow(1.0 + (static_cast<double>(i) + 1.0) * s, p2_);
      }
      const double nd = static_cast<double>(n);
      return 10.0 / nd / nd * (-1.0 + prod) + f_opt_ + box_penalty(x, n);
    }
    case 24: {
      constexpr double mu0 = 2.5, d = 1.0;
      const double s = 1.0 - 0.5 / (std::sqrt(static_cast<double>(n + 20)) - 4.1);
      const double mu1 = -std::sqrt((mu0 * mu0 - d) / s);
      for (int i = 0; i < n; ++i) u[i] = shift_[i] < 0.0 ? -(2.0 * x[i]) : 2.0 * x[i];
      t3_ = u.array() - mu0;
      t.noalias() = m_ * t3_;
      t3_.noalias() = r_ * t;
      double s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (int i = 0; i < n; ++i) {
        s1 += (u[i] - mu0) * (u[i] - mu0);
        s2 += (u[i] - mu1) * (u[i] - mu1);
        s3 += std::cos(kTwoPi * t3_[i]);
      }
      return std::min(s1, d * static_cast<double>(n) + s * s2) + 10.0 * (static_cast<double>(n) - s3) +
             1e4 * box_penalty(x, n) + f_opt_;
    }
    default:
      return 0.0;
  }
}

}  // namespace noisebench::bbob
