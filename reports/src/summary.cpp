#include <noisebench/reports/summary.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace noisebench::reports {

void mean_std(const std::vector<double>& v, double& mean, double& std) {
  if (v.empty()) {
    mean = std = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  double sum = 0;
  for (double x : v) sum += x;
  mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
}

std::vector<CellSummary> summarize(const nlohmann::json& cells_json, const std::vector<RunRecord>& runs) {
  std::vector<CellSummary> out;
  const int expected = cells_json.value("runs", 0);
  for (const auto& c : cells_json.at("cells")) {
    CellSummary s;
    s.cell = c.at("cell").get<std::size_t>();
    s.problem = c.at("problem").at("label").get<std::string>();
    s.noise = c.at("noise").at("label").get<std::string>();
    s.optimizer = c.at("optimizer").at("label").get<std::string>();
    s.expected = expected;
    out.push_back(std::move(s));
  }
  for (const auto& r : runs) {
    if (r.cell >= out.size()) continue;
    auto& s = out[r.cell];
    if (r.status == "ok" && std::isfinite(r.value)) {
      ++s.ok;
      s.values.push_back(r.value);
    } else {
      ++s.failed;
    }
  }
  for (auto& s : out) {
    mean_std(s.values, s.mean, s.std);
    if (s.values.empty()) {
      s.median = s.min = s.max = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::vector<double> v = s.values;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    s.min = v.front();
    s.max = v.back();
  }
  return out;
}

std::string summary_table(const std::vector<CellSummary>& cells) {
  std::size_t wp = 7, wn = 5, wo = 9;
  for (const auto& c : cells) {
    wp = std::max(wp, c.problem.size());
    wn = std::max(wn, c.noise.size());
    wo = std::max(wo, c.optimizer.size());
  }
  std::string s = fmt::format("{:<{}}  {:<{}}  {:<{}}  {:>7}  {:>12}  {:>12}\n", "problem", wp, "noise", wn,
                              "optimizer", wo, "runs", "mean", "std");
  for (const auto& c : cells) {
    std::string runs = fmt::format("{}/{}", c.ok, c.expected);
    if (c.failed > 0) runs += fmt::format(" ({} failed)", c.failed);
    const auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.4e}", v) : std::string("-"); };
    s += fmt::format("{:<{}}  {:<{}}  {:<{}}  {:>7}  {:>12}  {:>12}\n", c.problem, wp, c.noise, wn, c.optimizer, wo,
                     runs, num(c.mean), num(c.std));
  }
  return s;
}

}  // namespace noisebench::reports
