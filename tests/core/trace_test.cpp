// The trace a run writes (core/src/execute.cpp): its header, one line per
// iteration report, and every number in the text printf's `%.17g` gives it,
// so that a trace reads back as the doubles the run saw.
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

TEST(Trace, EveryNumberIsWrittenAsPrintf17g) {
  // Noise-free PSO on 2-D sphere: the values fall from about 10 to below
  // 1e-5, so the trace holds both plain and exponent notation.
  const auto doc = nlohmann::json::parse(R"({"name": "trace", "seed": 3, "runs": 1, "budget": {"evaluations": 3000},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "params": {"sigma": 0}}],
    "optimizers": [{"plugin": "pso"}]})");
  const Matrix m = Matrix::from_json(doc, "trace.json", test::bundled());
  const RunOutput out = execute_run(m, m.cells.at(0), 0, test::bundled());
  ASSERT_EQ(out.record.status, "ok") << out.record.message;

  std::istringstream in(out.trace_csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "iteration,evaluations,true_value,believed,population_mean,positions_mean");
  std::int64_t lines = 0, numbers = 0, exponents = 0, plain = 0;
  while (std::getline(in, line)) {
    const auto fields = split(line);
    ASSERT_EQ(fields.size(), 6U) << line;
    EXPECT_EQ(fields[0], std::to_string(lines)) << line;
    EXPECT_EQ(fields[1], std::to_string(std::strtoll(fields[1].c_str(), nullptr, 10))) << line;
    for (std::size_t k = 2; k < fields.size(); ++k) {
      ASSERT_FALSE(fields[k].empty()) << "field " << k << " of " << line;
      const double v = std::strtod(fields[k].c_str(), nullptr);
      EXPECT_EQ(fields[k], printf_17g(v)) << "field " << k << " of " << line;
      ++numbers;
      (fields[k].find('e') != std::string::npos ? exponents : plain) += 1;
    }
    ++lines;
  }
  EXPECT_EQ(lines, out.record.iterations + 1);  // the initial swarm, then each iteration
  EXPECT_GT(numbers, 400);
  EXPECT_GT(exponents, 0);
  EXPECT_GT(plain, 0);
}
