// CMA-ES after Hansen's tutorial (arXiv:1604.00772, Appendix A) and the
// uncertainty handling of Hansen, Niederberger, Guzzella & Koumoutsakos (IEEE
// TEC 13(1), 2009, Section III). cmaes.hpp gives the update equations and the
// defaults; docs/cmaes.md the choices where the papers are silent.
//
// Everything the generation loop touches is allocated before it starts: the
// samples are n x lambda matrices (one offspring per column, so a generation
// is one batch), B D is kept as one matrix so that sampling is one product,
// and the eigendecomposition reuses its solver's storage.
#include "cmaes.hpp"
#include "uncertainty.hpp"

#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace noisebench::cmaes {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Largest condition number of C the run continues with (then it stops).
constexpr double kMaxCondition = 1e14;

template <class E>
E parse(const std::string& s, std::initializer_list<std::pair<const char*, E>> table) {
  for (const auto& [k, v] : table) {
    if (s == k) return v;
  }
  throw ParameterError("unknown choice '" + s + "'");  // the schema has already checked it
}

}  // namespace

Settings Settings::from_json(const std::string& name, const nlohmann::json& p) {
  Settings s;
  if (p.contains("population_size")) {
    s.population_size = p.at("population_size").get<int>();
  }
  s.sigma0 = p.at("sigma0").get<double>();
  s.initial_mean = parse<InitialMean>(p.at("initial_mean").get<std::string>(),
                                      {{"uniform", InitialMean::uniform}, {"centre", InitialMean::centre}});
  s.boundary = parse<Boundary>(p.at("boundary").get<std::string>(),
                               {{"project", Boundary::project}, {"resample", Boundary::resample}});
  s.recommend =
      parse<Recommend>(p.at("recommend").get<std::string>(), {{"mean", Recommend::mean}, {"best", Recommend::best}});
  s.tol_x = p.at("tol_x").get<double>();
  s.uncertainty_handling = p.at("uncertainty_handling").get<bool>();
  if (p.contains("reevaluation_rate")) s.reevaluation_rate = p.at("reevaluation_rate").get<double>();
  s.epsilon = p.at("epsilon").get<double>();
  s.theta = p.at("theta").get<double>();
  s.c_s = p.at("c_s").get<double>();
  if (p.contains("alpha_sigma")) s.alpha_sigma = p.at("alpha_sigma").get<double>();
  s.treatment = parse<Treatment>(p.at("treatment").get<std::string>(),
                                 {{"sigma", Treatment::sigma}, {"evaluations", Treatment::evaluations}});
  s.alpha_evaluations = p.at("alpha_evaluations").get<double>();
  s.max_evaluations = p.at("max_evaluations").get<int>();
  if (s.population_size && *s.population_size < 2) {
    throw ParameterError(
        fmt::format("{}: population_size must be an integer in [2, 1000000], got {}", name, *s.population_size));
  }
  return s;
}

Constants Constants::make(int n, const Settings& s, const std::string& name) {
  Constants k;
  k.n = n;
  const double dn = n;
  k.lambda = s.population_size ? *s.population_size : 4 + static_cast<int>(std::floor(3.0 * std::log(dn)));
  if (k.lambda < 2) {
    throw ParameterError(fmt::format("{}: population_size must be an integer in [2, 1000000], got {}", name, k.lambda));
  }
  k.mu = k.lambda / 2;
  k.weights.resize(k.mu);
  for (int i = 0; i < k.mu; ++i) k.weights[i] = std::log((k.lambda + 1) / 2.0) - std::log(i + 1.0);
  k.weights /= k.weights.sum();
  k.mu_eff = 1.0 / k.weights.squaredNorm();
  const double me = k.mu_eff;
  k.c_sigma = (me + 2.0) / (dn + me + 5.0);
  k.d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((me - 1.0) / (dn + 1.0)) - 1.0) + k.c_sigma;
  k.c_c = (4.0 + me / dn) / (dn + 4.0 + 2.0 * me / dn);
  k.c_1 = 2.0 / ((dn + 1.3) * (dn + 1.3) + me);
  k.c_mu = std::min(1.0 - k.c_1, 2.0 * (me - 2.0 + 1.0 / me) / ((dn + 2.0) * (dn + 2.0) + me));
  k.chi_n = std::sqrt(dn) * (1.0 - 1.0 / (4.0 * dn) + 1.0 / (21.0 * dn * dn));
  k.eigen_gap = k.lambda / ((k.c_1 + k.c_mu) * dn * 10.0);
  k.reevaluation_rate = s.reevaluation_rate ? *s.reevaluation_rate : std::max(0.1, 2.0 / k.lambda);
  k.alpha_sigma = s.alpha_sigma ? *s.alpha_sigma : 1.0 + 2.0 / (dn + 10.0);
  return k;
}

CmaEs::CmaEs(const nlohmann::json& params, const std::string& name)
    : name_(name), s_(Settings::from_json(name_, params)) {}

void CmaEs::check(const ProblemInfo& info) const { require_initialisation_box(info); }

namespace {

/// The state of one run and the buffers of its generation loop.
class Run {
 public:
  Run(const Settings& s, const Constants& k, Objective& objective, RunContext& ctx)
      : s_(s), k_(k), obj_(objective), ctx_(ctx), info_(objective.info()), n_(k.n), lambda_(k.lambda) {
    const Box& box = require_initialisation_box(info_);
    if (info_.bounds) bounds_ = &*info_.bounds;
    m_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      m_[i] = s.initial_mean == InitialMean::centre ? 0.5 * (box.lower[i] + box.upper[i])
                                                    : ctx.init.uniform(box.lower[i], box.upper[i]);
    }
    double width = box.width().mean();
    if (!(width > 0.0)) width = 1.0;  // a degenerate box: a unit step, documented
    sigma_ = s.sigma0 * width;
    C_ = Eigen::MatrixXd::Identity(n_, n_);
    BD_ = C_;
    B_ = C_;
    inv_sqrt_C_ = C_;
    D_ = Eigen::VectorXd::Ones(n_);
    p_sigma_ = Eigen::VectorXd::Zero(n_);
    p_c_ = Eigen::VectorXd::Zero(n_);
    Z_.resize(n_, lambda_);
    Y_.resize(n_, lambda_);
    X_.resize(n_, lambda_);
    f_.resize(lambda_);
    v_.resize(lambda_);
    order_.resize(static_cast<std::size_t>(lambda_));
    y_w_.resize(n_);
    Y_sel_.resize(n_, k.mu);
    best_x_ = m_;
    best_v_ = std::numeric_limits<double>::infinity();
  }

  OptimizerResult go() {
    OptimizerResult r;
    report(0, kNaN);
    std::int64_t g = 0;
    std::string why = "budget exhausted";
    while (!obj_.stopped()) {
      const int per = std::max(1, static_cast<int>(std::lround(evals_per_candidate_)));
      sample();
      const Eigen::Index done = evaluate(X_, per, f_);
      if (done < lambda_) {
        // The budget ends inside this generation: its evaluated offspring count
        // for the best-point recommendation, the distribution is not updated.
        for (Eigen::Index j = 0; j < done; ++j) consider_best(oriented(f_[j]), j);
        cut_ = done;
        ++g;
        report(g, done > 0 ? f_.head(done).mean() : kNaN);
        if (obj_.used() == obj_.budget()) why = "budget exhausted (last generation cut)";
        break;
      }
      for (int j = 0; j < lambda_; ++j) v_[j] = oriented(f_[j]);
      if (s_.uncertainty_handling) handle_uncertainty(per);
      for (int j = 0; j < lambda_; ++j) consider_best(v_[j], j);
      update();
      ++g;
      report(g, f_.mean());
      if (!std::isfinite(sigma_) || !m_.allFinite()) {
        why = "stopped: the distribution is no longer finite";
        break;
      }
      if (sigma_ * std::sqrt(C_.diagonal().maxCoeff()) < s_.tol_x) {
        why = fmt::format("stopped: sigma * max sqrt(C_ii) below tol_x = {}", s_.tol_x);
        break;
      }
      if (condition_ > kMaxCondition) {
        why = fmt::format("stopped: condition number of C above {:g}", kMaxCondition);
        break;
      }
    }
    r.iterations = g;
    r.recommendation = recommendation();
    r.believed = believed();
    // The final population: the last generation's offspring that got all
    // their evaluations (all of them unless the budget cut it).
    const Eigen::Index keep = cut_ >= 0 ? cut_ : lambda_;
    r.population = X_.leftCols(keep);
    r.population_believed = f_.head(keep);
    if (s_.uncertainty_handling) {
      why += fmt::format(
          "; uncertainty: s_bar {:.6g}, max s_bar {:.6g}, treated {} of {} generations, {} re-evaluations, "
          "evaluations per candidate {:.6g}",
          s_bar_, max_s_bar_, treated_, measured_, reevaluations_, evals_per_candidate_);
    }
    r.message = why;
    return r;
  }

 private:
  /// Smaller is better.
  double oriented(double f) const noexcept { return info_.sense == Sense::minimize ? f : -f; }

  void consider_best(double v, Eigen::Index j) {
    if (v < best_v_) {
      best_v_ = v;
      best_x_ = X_.col(j);
    }
  }

  Eigen::VectorXd recommendation() const { return s_.recommend == Recommend::mean ? m_ : best_x_; }

  /// The believed value of the recommendation: for the best point its
  /// (mean) observed value; for the mean, which is never evaluated, the
  /// weighted mean of the values of the mu offspring it was recombined from.
  double believed() const noexcept {
    if (s_.recommend == Recommend::best) return std::isfinite(best_v_) ? oriented(best_v_) : kNaN;
    return mean_value_;
  }

  void report(std::int64_t g, double population_mean) {
    const Eigen::VectorXd rec = recommendation();
    ctx_.observer.on_iteration({g, obj_.used(), rec, believed(), population_mean, population_mean});
  }

  bool outside(const Eigen::Ref<const Eigen::VectorXd>& x) const noexcept {
    return bounds_ != nullptr && !bounds_->contains(x);
  }
  void project(Eigen::Ref<Eigen::VectorXd> x) const noexcept {
    x = x.cwiseMax(bounds_->lower).cwiseMin(bounds_->upper);
  }

  void draw(Eigen::Index j) {
    for (int i = 0; i < n_; ++i) Z_(i, j) = ctx_.algorithm.normal();
    Y_.col(j).noalias() = BD_ * Z_.col(j);
    X_.col(j) = m_ + sigma_ * Y_.col(j);
  }

  /// Draws lambda offspring and puts them inside the bounds.
  void sample() {
    for (int j = 0; j < lambda_; ++j) {
      for (int i = 0; i < n_; ++i) Z_(i, j) = ctx_.algorithm.normal();
    }
    Y_.noalias() = BD_ * Z_;
    X_ = (sigma_ * Y_).colwise() + m_;
    if (bounds_ == nullptr) return;
    for (int j = 0; j < lambda_; ++j) {
      if (!outside(X_.col(j))) continue;
      if (s_.boundary == Boundary::resample) {
        for (int t = 0; t < kMaxResamples && outside(X_.col(j)); ++t) draw(j);
        if (!outside(X_.col(j))) continue;
      }
      project(X_.col(j));
      Y_.col(j) = (X_.col(j) - m_) / sigma_;
    }
  }

  /// Evaluates each column of x `per` times into out (the mean of its
  /// values); returns how many candidates got all their evaluations.
  Eigen::Index evaluate(const Eigen::MatrixXd& x, int per, Eigen::VectorXd& out) {
    if (per == 1) return obj_.evaluate(x, out).evaluated;
    rep_x_.resize(n_, x.cols() * per);
    rep_f_.resize(x.cols() * per);
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      for (int t = 0; t < per; ++t) rep_x_.col(j * per + t) = x.col(j);
    }
    const Eigen::Index got = obj_.evaluate(rep_x_, rep_f_).evaluated;
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = rep_f_.segment(j * per, per).mean();
    return got / per;
  }

  /// Re-evaluates lambda_reev offspring, measures s and treats it (Hansen et
  /// al. 2009, Section III). The offspring re-evaluated are the first
  /// lambda_reev: all are independent draws, so any fixed choice is unbiased.
  void handle_uncertainty(int per) {
    const double expected = k_.reevaluation_rate * lambda_;
    int reev = static_cast<int>(std::floor(expected));
    // A draw only when r_lambda lambda is fractional: with r_lambda = 0 the
    // run is the plain CMA-ES's, number for number.
    if (expected > reev && ctx_.algorithm.uniform() < expected - reev) ++reev;
    reev = std::min(reev, lambda_);
    last_reevaluated_ = reev;
    if (reev == 0) return;
    X2_.resize(n_, reev);
    f2_.resize(reev);
    for (int j = 0; j < reev; ++j) {
      X2_.col(j) = X_.col(j);
      if (s_.epsilon > 0.0) {
        for (int i = 0; i < n_; ++i) z2_[i] = ctx_.algorithm.normal();
        X2_.col(j).noalias() += (s_.epsilon * sigma_) * (BD_ * z2_);
        if (outside(X2_.col(j))) project(X2_.col(j));
      }
    }
    if (evaluate(X2_, per, f2_) < reev) return;  // the budget ended: no measurement
    Eigen::VectorXd v2(reev);
    for (int j = 0; j < reev; ++j) v2[j] = oriented(f2_[j]);
    last_s_ = uncertainty_measure(v_, v2, s_.theta);
    s_bar_ = (1.0 - s_.c_s) * s_bar_ + s_.c_s * last_s_;
    max_s_bar_ = measured_ == 0 ? s_bar_ : std::max(max_s_bar_, s_bar_);
    ++measured_;
    reevaluations_ += static_cast<std::int64_t>(reev) * per;
    if (s_bar_ > 0.0) ++treated_;
    // Selection uses every evaluation made: the mean of the two values.
    for (int j = 0; j < reev; ++j) {
      v_[j] = 0.5 * (v_[j] + v2[j]);
      f_[j] = 0.5 * (f_[j] + f2_[j]);
    }
    if (s_.treatment == Treatment::sigma) {
      if (s_bar_ > 0.0) pending_sigma_factor_ = k_.alpha_sigma;
    } else if (s_bar_ > 0.0) {
      evals_per_candidate_ = std::min<double>(s_.max_evaluations, evals_per_candidate_ * s_.alpha_evaluations);
    } else if (s_bar_ < 0.0) {
      evals_per_candidate_ = std::max(1.0, evals_per_candidate_ / s_.alpha_evaluations);
    }
  }

  /// The CMA-ES update of one generation (tutorial, Appendix A).
  void update() {
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return v_[a] < v_[b]; });
    const int mu = k_.mu;
    mean_value_ = 0.0;
    for (int i = 0; i < mu; ++i) {
      Y_sel_.col(i) = Y_.col(order_[static_cast<std::size_t>(i)]);
      mean_value_ += k_.weights[i] * f_[order_[static_cast<std::size_t>(i)]];
    }
    y_w_.noalias() = Y_sel_ * k_.weights;
    m_ += sigma_ * y_w_;
    if (bounds_ != nullptr && outside(m_)) project(m_);  // only by rounding: a convex combination of box points

    const double cs = k_.c_sigma, cc = k_.c_c;
    tmp_.noalias() = inv_sqrt_C_ * y_w_;
    p_sigma_ = (1.0 - cs) * p_sigma_ + std::sqrt(cs * (2.0 - cs) * k_.mu_eff) * tmp_;
    ++generation_;
    const double ps_norm = p_sigma_.norm();
    const double h_sigma_bound = (1.4 + 2.0 / (n_ + 1.0)) * k_.chi_n;
    const bool h_sigma =
        ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs, 2.0 * static_cast<double>(generation_))) < h_sigma_bound;
    p_c_ = (1.0 - cc) * p_c_;
    if (h_sigma) p_c_ += std::sqrt(cc * (2.0 - cc) * k_.mu_eff) * y_w_;

    const double c1 = k_.c_1, cmu = k_.c_mu;
    const double delta = h_sigma ? 0.0 : cc * (2.0 - cc);
    Y_w_ = Y_sel_ * k_.weights.asDiagonal();
    C_ *= 1.0 - c1 - cmu + c1 * delta;
    C_.noalias() += c1 * (p_c_ * p_c_.transpose());
    C_.noalias() += cmu * (Y_w_ * Y_sel_.transpose());

    sigma_ *= std::exp((cs / k_.d_sigma) * (ps_norm / k_.chi_n - 1.0));
    sigma_ *= pending_sigma_factor_;
    pending_sigma_factor_ = 1.0;

    evals_since_eigen_ += lambda_;
    if (evals_since_eigen_ > k_.eigen_gap) decompose();
  }

  void decompose() {
    evals_since_eigen_ = 0;
    // The rank-mu sum is symmetric only up to rounding: mirror the lower
    // triangle (the one the solver reads) so that C stays symmetric to the bit.
    for (int j = 1; j < n_; ++j) {
      for (int i = 0; i < j; ++i) C_(i, j) = C_(j, i);
    }
    solver_.compute(C_);
    if (solver_.info() != Eigen::Success) {
      condition_ = std::numeric_limits<double>::infinity();
      return;
    }
    const Eigen::VectorXd& ev = solver_.eigenvalues();
    D_ = ev.cwiseMax(0.0).cwiseSqrt();
    const double dmin = D_.minCoeff(), dmax = D_.maxCoeff();
    condition_ = dmin > 0.0 ? (dmax / dmin) * (dmax / dmin) : std::numeric_limits<double>::infinity();
    if (!(dmin > 0.0)) return;
    B_ = solver_.eigenvectors();
    BD_ = B_ * D_.asDiagonal();
    inv_sqrt_C_.noalias() = B_ * D_.cwiseInverse().asDiagonal() * B_.transpose();
  }

  const Settings& s_;
  const Constants& k_;
  Objective& obj_;
  RunContext& ctx_;
  const ProblemInfo& info_;
  const Box* bounds_ = nullptr;
  int n_, lambda_;

  Eigen::VectorXd m_, D_, p_sigma_, p_c_, y_w_, tmp_, f_, v_, f2_, best_x_;
  Eigen::MatrixXd C_, B_, BD_, inv_sqrt_C_, Z_, Y_, X_, X2_, Y_sel_, Y_w_, rep_x_;
  Eigen::VectorXd rep_f_;
  Eigen::VectorXd z2_ = Eigen::VectorXd(n_);
  std::vector<int> order_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  double sigma_ = 1.0, best_v_ = 0.0, mean_value_ = kNaN, condition_ = 1.0, evals_since_eigen_ = 0.0;
  std::int64_t generation_ = 0;
  Eigen::Index cut_ = -1;  ///< offspring evaluated in a generation cut by the budget (-1: none)

  // UH-CMA-ES
  double s_bar_ = 0.0, last_s_ = 0.0, evals_per_candidate_ = 1.0, pending_sigma_factor_ = 1.0;
  double max_s_bar_ = 0.0;
  int last_reevaluated_ = 0;
  std::int64_t measured_ = 0, treated_ = 0, reevaluations_ = 0;
};

}  // namespace

OptimizerResult CmaEs::run(Objective& objective, RunContext& context) {
  const ProblemInfo& info = objective.info();
  check(info);
  const Constants k = Constants::make(info.dimension, s_, name_);
  Run run(s_, k, objective, context);
  return run.go();
}

}  // namespace noisebench::cmaes
