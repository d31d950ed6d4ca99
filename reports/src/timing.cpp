// Google Benchmark JSON output as a table. Fields that Google Benchmark itself
// writes are listed below; every other numeric field of a benchmark entry is a
// counter (user counters are written flat into the entry).
#include "text.hpp"

#include <noisebench/reports/timing.hpp>

#include <fmt/format.h>

#include <set>

namespace noisebench::reports {

namespace {

const std::set<std::string>& standard_fields() {
  static const std::set<std::string> f{"name",
                                       "family_index",
                                       "per_family_instance_index",
                                       "run_name",
                                       "run_type",
                                       "repetitions",
                                       "repetition_index",
                                       "threads",
                                       "iterations",
                                       "real_time",
                                       "cpu_time",
                                       "time_unit",
                                       "aggregate_name",
                                       "aggregate_unit",
                                       "label",
                                       "error_occurred",
                                       "error_message"};
  return f;
}

std::vector<std::string> counter_names(const std::vector<TimingRow>& rows) {
  std::set<std::string> names;
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.counters) names.insert(k);
  }
  return {names.begin(), names.end()};
}

std::string counter_text(const TimingRow& r, const std::string& k) {
  const auto it = r.counters.find(k);
  return it == r.counters.end() ? std::string() : detail::num(it->second, 4);
}

}  // namespace

std::vector<TimingRow> timing_rows(const ResultsData& data) {
  std::vector<TimingRow> rows;
  for (const auto& bf : data.benchmarks) {
    for (const auto& b : bf.doc.at("benchmarks")) {
      if (!b.is_object()) continue;
      TimingRow r;
      r.file = bf.file.string();
      r.name = b.value("name", std::string("?"));
      r.real_time = b.value("real_time", 0.0);
      r.cpu_time = b.value("cpu_time", 0.0);
      r.time_unit = b.value("time_unit", std::string("ns"));
      r.iterations = b.value("iterations", std::int64_t{0});
      if (b.value("error_occurred", false)) r.error = b.value("error_message", std::string("error"));
      for (const auto& [k, v] : b.items()) {
        if (!standard_fields().count(k) && v.is_number()) r.counters[k] = v.get<double>();
      }
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

std::string timing_markdown(const std::vector<TimingRow>& rows) {
  if (rows.empty()) return {};
  const auto counters = counter_names(rows);
  std::string s = "| file | name | real_time | cpu_time | time_unit | iterations |";
  for (const auto& c : counters) s += fmt::format(" {} |", detail::md_escape(c));
  s += "\n|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < counters.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows) {
    s += fmt::format("| {} | {}{} | {} | {} | {} | {} |", detail::md_escape(r.file), detail::md_escape(r.name),
                     r.error.empty() ? "" : " (error: " + detail::md_escape(r.error) + ")", detail::num(r.real_time),
                     detail::num(r.cpu_time), r.time_unit, r.iterations);
    for (const auto& c : counters) s += fmt::format(" {} |", counter_text(r, c));
    s += "\n";
  }
  return s;
}

std::string timing_csv(const std::vector<TimingRow>& rows) {
  if (rows.empty()) return {};
  const auto counters = counter_names(rows);
  std::string s = "file,name,real_time,cpu_time,time_unit,iterations,error";
  for (const auto& c : counters) s += fmt::format(",{}", detail::csv_field(c));
  s += "\n";
  for (const auto& r : rows) {
    s += fmt::format("{},{},{},{},{},{},{}", detail::csv_field(r.file), detail::csv_field(r.name),
                     detail::full(r.real_time), detail::full(r.cpu_time), r.time_unit, r.iterations,
                     detail::csv_field(r.error));
    for (const auto& c : counters) {
      const auto it = r.counters.find(c);
      s += fmt::format(",{}", it == r.counters.end() ? std::string() : detail::full(it->second));
    }
    s += "\n";
  }
  return s;
}

std::string timing_html(const std::vector<TimingRow>& rows) {
  if (rows.empty()) return {};
  const auto counters = counter_names(rows);
  std::string s =
      "<table>\n<thead><tr><th>file</th><th>name</th><th>real_time</th><th>cpu_time</th><th>time_unit</th>"
      "<th>iterations</th>";
  for (const auto& c : counters) s += "<th>" + detail::html_escape(c) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    s += fmt::format(
        "<tr><td>{}</td><th>{}{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td>", detail::html_escape(r.file),
        detail::html_escape(r.name),
        r.error.empty() ? "" : " <span class=\"missing\">(error: " + detail::html_escape(r.error) + ")</span>",
        detail::num(r.real_time), detail::num(r.cpu_time), detail::html_escape(r.time_unit), r.iterations);
    for (const auto& c : counters) s += "<td>" + counter_text(r, c) + "</td>";
    s += "</tr>\n";
  }
  return s + "</tbody>\n</table>\n";
}

}  // namespace noisebench::reports
