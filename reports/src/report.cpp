// write_report: gathers the report's content and writes its files.
#include "anytime_report.hpp"
#include "figure_script.hpp"
#include "report_content.hpp"
#include "text.hpp"

#include <noisebench/reports/report.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace fs = std::filesystem;

namespace noisebench::reports {

namespace {

std::string failures_csv(const std::vector<const RunRecord*>& failures) {
  std::string s = "cell,problem,noise,optimizer,run,seed,status,evaluations,error\n";
  for (const RunRecord* r : failures) {
    s += fmt::format("{},{},{},{},{},{},{},{},{}\n", r->cell, detail::csv_field(r->problem),
                     detail::csv_field(r->noise), detail::csv_field(r->optimizer), r->run, r->seed, r->status,
                     r->evaluations, detail::csv_field(r->error));
  }
  return s;
}

}  // namespace

namespace detail {

std::string overview_line(const ReportContent& c) {
  const ResultsData& d = *c.data;
  const std::string name = d.matrix.is_object() ? d.matrix.value("name", std::string("matrix")) : "matrix";
  return fmt::format("{}: {} cells x {} runs; {} of {} runs recorded, {} ok, {} failed", name, d.cells.size(),
                     d.runs_expected, d.runs.size(), d.cells.size() * static_cast<std::size_t>(d.runs_expected),
                     c.runs_ok, c.failures.size());
}

}  // namespace detail

AnytimeOptions resolve_anytime_options(const nlohmann::json& matrix, const std::string& file,
                                       const AnytimeOverrides& o) {
  AnytimeOptions a;
  if (matrix.is_object() && matrix.contains("report")) a = parse_anytime_options(matrix.at("report"), file, a);
  if (o.per_decade) a.per_decade = *o.per_decade;
  if (o.exponents) {
    a.from_exponent = o.exponents->first;
    a.to_exponent = o.exponents->second;
  }
  if (o.absolute) a.absolute = *o.absolute;
  if (o.budgets) a.budgets = *o.budgets;
  validate_anytime_options(a, "report");
  return a;
}

namespace {

/// The failed runs (not ok, or no finite value) and the cells missing successful runs.
void sort_runs(const ResultsData& data, detail::ReportContent& c) {
  for (const auto& r : data.runs) {
    if (r.status == "ok" && std::isfinite(r.value))
      ++c.runs_ok;
    else
      c.failures.push_back(&r);
  }
  for (const auto& cell : data.cells) {
    detail::IncompleteCell ic{&cell, 0, 0, data.runs_expected};
    for (const RunRecord* r : data.runs_of(cell.index)) {
      ++ic.recorded;
      if (r->status == "ok" && std::isfinite(r->value)) ++ic.ok;
    }
    if (ic.ok < ic.expected) c.incomplete.push_back(ic);
  }
}

/// tables/: each table as Markdown, LaTeX and CSV, the ranks, the failures and the timing.
void write_tables(const detail::ReportContent& c, const fs::path& out_dir) {
  for (const auto& t : c.tables) {
    write_file_atomically(out_dir / "tables" / (t.id + ".md"), "## " + t.title + "\n\n" + to_markdown(t));
    write_file_atomically(out_dir / "tables" / (t.id + ".tex"), to_latex(t));
    write_file_atomically(out_dir / "tables" / (t.id + ".csv"), to_csv(t));
  }
  write_file_atomically(out_dir / "tables" / "ranks.md", to_markdown(c.ranks));
  write_file_atomically(out_dir / "tables" / "ranks.tex", to_latex(c.ranks));
  write_file_atomically(out_dir / "tables" / "ranks.csv", to_csv(c.ranks));
  write_file_atomically(out_dir / "tables" / "failures.csv", failures_csv(c.failures));
  if (!c.timing.empty()) {
    write_file_atomically(out_dir / "tables" / "timing.md", timing_markdown(c.timing));
    write_file_atomically(out_dir / "tables" / "timing.csv", timing_csv(c.timing));
  }
}

/// figures/ and the anytime views, every figure rendered together at the end.
void write_all_figures(const ResultsData& data, const AnytimeOptions& anytime_options, const ReportOptions& options,
                       unsigned threads, const fs::path& out_dir, detail::ReportContent& c) {
  FigureOptions deferred = options.figures;
  deferred.render = false;  // all figures are rendered together below
  deferred.png_terminal = detail::png_terminal(options.figures);
  c.figures = write_figures(data, c.tables, out_dir, deferred, c.notes);
  if (options.anytime_views) {
    c.anytime = detail::build_anytime(data, anytime_options, threads);
    detail::write_anytime(c.anytime, out_dir, deferred, deferred.png_terminal);
    c.notes.insert(c.notes.end(), c.anytime.notes.begin(), c.anytime.notes.end());
    c.figures.insert(c.figures.end(), c.anytime.figures.begin(), c.anytime.figures.end());
  }
  if (options.figures.render) detail::render_figures(c.figures, out_dir, options.figures, c.notes);
}

}  // namespace

ReportSummary write_report(const fs::path& results_dir, const fs::path& out_dir, const Registry* registry,
                           const ReportOptions& options) {
  const ResultsData data = load_results(results_dir, registry, options.skip_bad);
  const AnytimeOptions anytime_options =
      resolve_anytime_options(data.matrix, store_path(results_dir, StorePart::matrix).string(), options.anytime);
  const unsigned threads =
      options.threads > 0 ? options.threads : std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  detail::ReportContent c;
  c.data = &data;
  c.notes = data.notes;
  c.tables = build_tables(data, options.rows, options.alpha);
  c.ranks = build_ranks(c.tables);
  c.timing = timing_rows(data);
  sort_runs(data, c);

  fs::create_directories(out_dir);
  write_tables(c, out_dir);
  write_all_figures(data, anytime_options, options, threads, out_dir, c);
  write_file_atomically(out_dir / "index.html", detail::render_html(c));
  write_file_atomically(out_dir / "report.md", detail::render_markdown(c));

  ReportSummary s;
  s.dir = out_dir;
  s.tables = c.tables.size() + c.anytime.tables.size();
  for (const auto& f : c.figures) s.figures += f.rendered ? 1 : 0;
  s.failed_runs = c.failures.size();
  s.notes = c.notes;
  return s;
}

}  // namespace noisebench::reports
