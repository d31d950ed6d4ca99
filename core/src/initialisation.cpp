#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>

#include <fmt/format.h>

#include <cmath>

namespace noisebench {

const Box& require_initialisation_box(const ProblemInfo& info) {
  const Box* box = info.initialisation_box();
  if (box == nullptr) {
    throw ConfigError(
        "needs a bounded problem or an initialisation box, and this problem has neither (bounds and init_box are "
        "empty)");
  }
  if (info.dimension < 1 || box->size() != info.dimension) {
    throw ConfigError(fmt::format("needs an initialisation box of the problem's dimension {}, got one of size {}",
                                  info.dimension, box->size()));
  }
  for (Eigen::Index j = 0; j < box->size(); ++j) {
    if (!std::isfinite(box->lower[j]) || !std::isfinite(box->upper[j]) || box->lower[j] > box->upper[j]) {
      throw ConfigError(
          fmt::format("needs a finite initialisation box with lower <= upper, got [{}, {}] in dimension {}",
                      box->lower[j], box->upper[j], j));
    }
  }
  return *box;
}

void sample_uniform(Eigen::Ref<Eigen::MatrixXd> x, const Box& box, Rng& rng) noexcept {
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) x(i, j) = rng.uniform(box.lower[i], box.upper[i]);
  }
}

void clamp_into(Eigen::Ref<Eigen::MatrixXd> x, const Box& bounds) noexcept {
  for (Eigen::Index j = 0; j < x.cols(); ++j) x.col(j) = x.col(j).cwiseMax(bounds.lower).cwiseMin(bounds.upper);
}

}  // namespace noisebench
