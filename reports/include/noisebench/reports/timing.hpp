/// @file timing.hpp
/// The timing table folded into a report from Google Benchmark JSON output
/// (`--benchmark_out=FILE --benchmark_out_format=json`) found in the results
/// directory: one row per benchmark with its user counters.
#pragma once

#include <noisebench/reports/dataset.hpp>

#include <map>
#include <string>
#include <vector>

namespace noisebench::reports {

/// One benchmark of one file.
struct TimingRow {
  std::string file;  ///< relative to the results directory
  std::string name;
  double real_time = 0, cpu_time = 0;
  std::string time_unit;
  std::int64_t iterations = 0;
  std::map<std::string, double> counters;  ///< every other numeric field (items_per_second, user counters)
  std::string error;                       ///< error_message when the benchmark reported one
};

/// Rows of every benchmark file of `data`, in file then benchmark order.
std::vector<TimingRow> timing_rows(const ResultsData& data);

/// Writers; each empty when there are no rows.
std::string timing_markdown(const std::vector<TimingRow>& rows);
std::string timing_csv(const std::vector<TimingRow>& rows);
std::string timing_html(const std::vector<TimingRow>& rows);

}  // namespace noisebench::reports
