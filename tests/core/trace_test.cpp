// The trace a run writes (core/src/execute.cpp): its header, six fields a
// line, every number as printf's `%.17g` writes it (so that a trace reads
// back as the doubles the run saw) and a NaN as an empty field.
#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace noisebench;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string printf_17g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

TEST(Trace, EveryNumberIsWrittenAsPrintf17gAndNotANumberAsAnEmptyField) {
  // Noise-free 2-D sphere. PSO's values fall from about 20 to about 1e-27,
  // so its trace holds both plain and exponent notation. NLopt's runs report
  // no population: that field is NaN, written as nothing.
  const auto doc = nlohmann::json::parse(R"({"name": "trace", "seed": 3, "runs": 1, "budget": {"evaluations": 3000},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "params": {"sigma": 0}}],
    "optimizers": [{"plugin": "pso"}, {"plugin": "nlopt"}]})");
  const Matrix m = Matrix::from_json(doc, "trace.json", test::bundled());
  ASSERT_EQ(m.cells.size(), 2U);
  for (const auto& cell : m.cells) {
    SCOPED_TRACE(cell.optimizer.label);
    const bool has_population = cell.optimizer.label == "pso";
    const RunOutput out = execute_run(m, cell, 0, test::bundled());
    ASSERT_EQ(out.record.status, "ok") << out.record.message;

    std::istringstream in(out.trace_csv);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, "iteration,evaluations,true_value,believed,population_mean,positions_mean");
    std::int64_t lines = 0, numbers = 0, exponents = 0, plain = 0;
    while (std::getline(in, line)) {
      const auto fields = split(line);
      ASSERT_EQ(fields.size(), 6U) << line;
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(fields[k], std::to_string(std::strtoll(fields[k].c_str(), nullptr, 10))) << line;
      }
      for (std::size_t k = 2; k < fields.size(); ++k) {
        if (k == 4 && !has_population) {
          EXPECT_EQ(fields[k], "") << line;
          continue;
        }
        ASSERT_FALSE(fields[k].empty()) << "field " << k << " of " << line;
        const double v = std::strtod(fields[k].c_str(), nullptr);
        EXPECT_EQ(fields[k], printf_17g(v)) << "field " << k << " of " << line;
        ++numbers;
        (fields[k].find('e') != std::string::npos ? exponents : plain) += 1;
      }
      ++lines;
    }
    EXPECT_GT(lines, 100);
    EXPECT_GT(numbers, 300);
    EXPECT_GT(exponents, 0);
    EXPECT_GT(plain, 0);
  }
}
