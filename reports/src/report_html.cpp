// The report's two readable forms: index.html and report.md.
#include "report_content.hpp"
#include "text.hpp"

#include <fmt/format.h>

namespace noisebench::reports::detail {

namespace {

constexpr const char* kStyle =
    R"(body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}
th,td{padding:.25em .7em;text-align:right;border-top:1px solid #ddd}
thead th{border-top:2px solid #333;border-bottom:1px solid #333}
tbody tr:last-child th,tbody tr:last-child td{border-bottom:2px solid #333}
tbody th{text-align:left;font-weight:normal}
th:first-child{text-align:left}
td.text,th.text{text-align:left}
.note{font-size:.85em;color:#555;max-width:60em}
.missing{color:#b00}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{font-size:.85em;color:#555}
.links a{margin-right:.8em}
code{background:#f4f4f4;padding:0 .2em}
details{margin:.4em 0}summary{cursor:pointer})";

std::string manifest_value(const ResultsData& d, const char* key) {
  if (!d.manifest.is_object() || !d.manifest.contains(key)) return "";
  const auto& v = d.manifest.at(key);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

const char* kind_title(const std::string& kind) {
  if (kind == "convergence") return "Convergence";
  if (kind == "population") return "Mean population performance";
  if (kind == "final") return "Final performance";
  return "Robot trajectories";
}

const char* const kKinds[] = {"convergence", "population", "final", "trajectory"};

std::string file_links_html(const std::string& id) {
  return fmt::format(
      "<p class=\"links\">Also as <a href=\"tables/{0}.md\">Markdown</a> <a href=\"tables/{0}.tex\">LaTeX</a> "
      "<a href=\"tables/{0}.csv\">CSV</a></p>\n",
      id);
}

std::string figure_html(const Figure& f) {
  std::string s = "<figure id=\"fig-" + html_escape(f.id) + "\">\n";
  if (f.rendered) {
    s += "<img src=\"" + html_escape(f.svg.generic_string()) + "\" alt=\"" + html_escape(f.title) + "\">\n";
  } else {
    s += "<p class=\"missing\">" + html_escape(f.title) + ": not rendered" +
         (f.error.empty() ? std::string() : " (" + html_escape(f.error) + ")") + "</p>\n";
  }
  s += "<figcaption>" + html_escape(f.caption) + "<br><span class=\"links\">";
  if (f.rendered) {
    s += "<a href=\"" + html_escape(f.svg.generic_string()) + "\">SVG</a><a href=\"" +
         html_escape(f.png.generic_string()) + "\">PNG</a>";
  }
  s += "<a href=\"" + html_escape(f.data.generic_string()) + "\">data</a><a href=\"" +
       html_escape(f.script.generic_string()) + "\">gnuplot script</a></span></figcaption>\n</figure>\n";
  return s;
}

std::string md_figure(const Figure& f) {
  if (f.rendered) {
    return fmt::format("\n![{}]({})\n\n{} [PNG]({}), [data]({}), [script]({}).\n", md_escape(f.title),
                       f.svg.generic_string(), f.caption, f.png.generic_string(), f.data.generic_string(),
                       f.script.generic_string());
  }
  return fmt::format("\n{}: not rendered. [data]({}), [script]({}).\n", f.title, f.data.generic_string(),
                     f.script.generic_string());
}

const Figure* find_figure(const ReportContent& c, const std::string& id) {
  for (const auto& f : c.figures) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

std::string targets_text(const AnytimeContent& a) {
  const auto& o = a.options;
  std::string s = o.absolute.empty()
                      ? fmt::format(
                            "Targets: f_opt + \u0394f (f_opt - \u0394f when maximising) with \u0394f from 10^{} "
                            "down to 10^{}, {} per decade.",
                            o.from_exponent, o.to_exponent, o.per_decade)
                      : fmt::format("Targets: the absolute values {}.", fmt::join(o.absolute, ", "));
  return s +
         " A run hits a target at the first evaluation count at which the noise-free value of a recommendation "
         "it reported reaches it (never a noisy value): under noise the optimizer need not know it hit, and its "
         "final recommendation may be worse.";
}

std::string anytime_html(const ReportContent& c) {
  const AnytimeContent& a = c.anytime;
  std::string s = "<h2 id=\"ert\">Targets and expected running time</h2>\n<p class=\"note\">" +
                  html_escape(targets_text(a)) + "</p>\n";
  if (a.problems.empty()) return s + "<p>No problem with targets (see the notes).</p>\n";
  for (const auto& t : a.tables) {
    if (t.id.rfind("ert_overview", 0) != 0) continue;
    s += "<h3 id=\"table-" + html_escape(t.id) + "\">" + html_escape(t.title) + "</h3>\n" + to_html(t) +
         file_links_html(t.id);
  }
  s += "<h3>ERT per problem</h3>\n";
  for (const auto& t : a.tables) {
    if (t.id.rfind("ert_", 0) != 0 || t.id.rfind("ert_overview", 0) == 0) continue;
    s += "<details id=\"table-" + html_escape(t.id) + "\"><summary>" + html_escape(t.title) + "</summary>\n" +
         to_html(t) + file_links_html(t.id) + "</details>\n";
  }
  s += "<h2 id=\"ecdf\">Runtime ECDFs</h2>\n";
  for (const auto& g : a.groups) {
    if (const Figure* f = find_figure(c, "ecdf_" + g.id)) s += figure_html(*f);
  }
  s += "<h2 id=\"fixed-budget\">Fixed budget</h2>\n";
  for (const auto& g : a.groups) {
    const std::string id = "fixed_budget_" + g.id;
    for (const auto& t : a.tables) {
      if (t.id == id)
        s += "<h3 id=\"table-" + html_escape(t.id) + "\">" + html_escape(t.title) + "</h3>\n" + to_html(t) +
             file_links_html(t.id);
    }
    if (const Figure* f = find_figure(c, id)) s += figure_html(*f);
  }
  return s;
}

std::string anytime_markdown(const ReportContent& c) {
  const AnytimeContent& a = c.anytime;
  std::string s = "\n## Targets and expected running time\n\n" + targets_text(a) + "\n";
  for (const auto& t : a.tables) {
    if (t.id.rfind("ert_overview", 0) != 0) continue;
    s += fmt::format("\n### {}\n\n{}\nAlso as [LaTeX](tables/{}.tex) and [CSV](tables/{}.csv).\n", t.title,
                     to_markdown(t), t.id, t.id);
  }
  s += "\nERT per problem:";
  for (const auto& t : a.tables) {
    if (t.id.rfind("ert_", 0) == 0 && t.id.rfind("ert_overview", 0) != 0)
      s += fmt::format(" [{}](tables/{}.md)", t.title, t.id);
  }
  s += "\n\n## Runtime ECDFs\n";
  for (const auto& g : a.groups) {
    if (const Figure* f = find_figure(c, "ecdf_" + g.id)) s += md_figure(*f);
  }
  s += "\n## Fixed budget\n";
  for (const auto& g : a.groups) {
    const std::string id = "fixed_budget_" + g.id;
    for (const auto& t : a.tables) {
      if (t.id == id) s += fmt::format("\n### {}\n\n{}", t.title, to_markdown(t));
    }
    if (const Figure* f = find_figure(c, id)) s += md_figure(*f);
  }
  return s;
}

/// The page's head, title, description, provenance table and contents line.
std::string html_head(const ReportContent& c) {
  const ResultsData& d = *c.data;
  const std::string name = d.matrix.is_object() ? d.matrix.value("name", std::string("matrix")) : "matrix";
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  s += "<title>noisebench report: " + html_escape(name) + "</title>\n<style>\n" + kStyle +
       "\n</style>\n</head>\n<body>\n";
  s += "<h1>noisebench report: " + html_escape(name) + "</h1>\n";
  if (d.matrix.is_object() && d.matrix.contains("description") && d.matrix["description"].is_string()) {
    s += "<p>" + html_escape(d.matrix["description"].get<std::string>()) + "</p>\n";
  }
  s += "<p>" + html_escape(overview_line(c)) + ".</p>\n<table>\n";
  for (const char* key : {"noisebench_version", "git_commit", "build_type", "host", "start_time"}) {
    const std::string v = manifest_value(d, key);
    if (!v.empty())
      s += fmt::format("<tr><th class=\"text\">{}</th><td class=\"text\">{}</td></tr>\n", key, html_escape(v));
  }
  s += "</table>\n<p class=\"links\">Contents: <a href=\"#tables\">tables</a> <a href=\"#ranks\">ranks</a> "
       "<a href=\"#figures\">figures</a> <a href=\"#ert\">ERT</a> <a href=\"#ecdf\">runtime ECDFs</a> "
       "<a href=\"#fixed-budget\">fixed budget</a>";
  if (!c.timing.empty()) s += " <a href=\"#timing\">timing</a>";
  s += " <a href=\"#failures\">failed runs</a> &middot; <a href=\"report.md\">report.md</a></p>\n";
  return s;
}

/// The notes (when there are any), the tables and the average ranks.
std::string html_notes_and_tables(const ReportContent& c) {
  std::string s;
  if (!c.notes.empty()) {
    s += "<h2 id=\"notes\">Notes</h2>\n<ul>\n";
    for (const auto& n : c.notes) s += "<li>" + html_escape(n) + "</li>\n";
    s += "</ul>\n";
  }
  s += "<h2 id=\"tables\">Tables</h2>\n";
  if (c.tables.empty()) s += "<p>No cells.</p>\n";
  for (const auto& t : c.tables) {
    s += "<h3 id=\"table-" + html_escape(t.id) + "\">" + html_escape(t.title) + "</h3>\n" + to_html(t) +
         file_links_html(t.id);
  }
  s += "<h2 id=\"ranks\">Average ranks</h2>\n" + to_html(c.ranks) + file_links_html("ranks");
  return s;
}

/// The figures, by kind.
std::string html_figures(const ReportContent& c) {
  std::string s =
      "<h2 id=\"figures\">Figures</h2>\n<p class=\"note\">Each figure's data (.dat) and gnuplot script (.gp) are in "
      "figures/; edit a script and run <code>gnuplot NAME.gp</code> there to restyle it.</p>\n";
  if (c.figures.empty()) s += "<p>No figures (no traces recorded).</p>\n";
  for (const char* kind : kKinds) {
    bool header = false;
    for (const auto& f : c.figures) {
      if (f.kind != kind) continue;
      if (!header) s += fmt::format("<h3>{}</h3>\n", kind_title(kind));
      header = true;
      s += figure_html(f);
    }
  }
  return s;
}

/// The timing table, when there is one.
std::string html_timing(const ReportContent& c) {
  if (c.timing.empty()) return "";
  return "<h2 id=\"timing\">Timing</h2>\n" + timing_html(c.timing) +
         "<p class=\"links\">Also as <a href=\"tables/timing.md\">Markdown</a> <a "
         "href=\"tables/timing.csv\">CSV</a></p>\n";
}

/// The failed runs and the cells missing successful runs.
std::string html_failures(const ReportContent& c) {
  std::string s = "<h2 id=\"failures\">Failed runs</h2>\n";
  if (c.failures.empty()) {
    s += "<p>None.</p>\n";
  } else {
    s += "<table>\n<thead><tr><th>cell</th><th class=\"text\">problem</th><th class=\"text\">noise</th>"
         "<th class=\"text\">optimizer</th><th>run</th><th>seed</th><th class=\"text\">status</th>"
         "<th class=\"text\">message</th></tr></thead>\n<tbody>\n";
    for (const RunRecord* r : c.failures) {
      s += fmt::format(
          "<tr><td>{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td><td>{}</td>"
          "<td>{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td></tr>\n",
          r->cell, html_escape(r->problem), html_escape(r->noise), html_escape(r->optimizer), r->run, r->seed,
          html_escape(r->status), html_escape(r->error.empty() ? "(non-finite value)" : r->error));
    }
    s += "</tbody>\n</table>\n";
  }
  s += "<p class=\"links\"><a href=\"tables/failures.csv\">failures.csv</a></p>\n";
  if (!c.incomplete.empty()) {
    s += "<h3 id=\"incomplete\">Cells missing successful runs</h3>\n<table>\n<thead><tr><th>cell</th>"
         "<th class=\"text\">problem</th><th class=\"text\">noise</th><th class=\"text\">optimizer</th>"
         "<th>recorded</th><th>ok</th><th>expected</th></tr></thead>\n<tbody>\n";
    for (const auto& ic : c.incomplete) {
      s += fmt::format(
          "<tr><td>{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td></tr>\n",
          ic.cell->index, html_escape(ic.cell->problem), html_escape(ic.cell->noise), html_escape(ic.cell->optimizer),
          ic.recorded, ic.ok, ic.expected);
    }
    s += "</tbody>\n</table>\n";
  }
  return s;
}

}  // namespace

std::string render_html(const ReportContent& c) {
  return html_head(c) + html_notes_and_tables(c) + html_figures(c) + anytime_html(c) + html_timing(c) +
         html_failures(c) + "<p class=\"note\">Written by noisebench report.</p>\n</body>\n</html>\n";
}

std::string render_markdown(const ReportContent& c) {
  const ResultsData& d = *c.data;
  const std::string name = d.matrix.is_object() ? d.matrix.value("name", std::string("matrix")) : "matrix";
  std::string s = "# noisebench report: " + name + "\n\n";
  if (d.matrix.is_object() && d.matrix.contains("description") && d.matrix["description"].is_string()) {
    s += d.matrix["description"].get<std::string>() + "\n\n";
  }
  s += overview_line(c) + ".\n\n";
  for (const char* key : {"noisebench_version", "git_commit", "build_type", "host", "start_time"}) {
    const std::string v = manifest_value(d, key);
    if (!v.empty()) s += fmt::format("- {}: {}\n", key, v);
  }
  if (!c.notes.empty()) {
    s += "\n## Notes\n\n";
    for (const auto& n : c.notes) s += "- " + n + "\n";
  }
  s += "\n## Tables\n";
  for (const auto& t : c.tables) {
    s += fmt::format("\n### {}\n\n{}\nAlso as [LaTeX](tables/{}.tex) and [CSV](tables/{}.csv).\n", t.title,
                     to_markdown(t), t.id, t.id);
  }
  s += "\n## Average ranks\n\n" + to_markdown(c.ranks);
  s += "\n## Figures\n\nEach figure's data (.dat) and gnuplot script (.gp) are in figures/.\n";
  for (const char* kind : kKinds) {
    bool header = false;
    for (const auto& f : c.figures) {
      if (f.kind != kind) continue;
      if (!header) s += fmt::format("\n### {}\n", kind_title(kind));
      header = true;
      s += md_figure(f);
    }
  }
  s += anytime_markdown(c);
  if (!c.timing.empty()) s += "\n## Timing\n\n" + timing_markdown(c.timing);
  s += "\n## Failed runs\n\n";
  if (c.failures.empty())
    s += "None.\n";
  else {
    s += "| cell | problem | noise | optimizer | run | seed | status | message |\n|---|---|---|---|---|---|---|---|\n";
    for (const RunRecord* r : c.failures) {
      s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", r->cell, md_escape(r->problem),
                       md_escape(r->noise), md_escape(r->optimizer), r->run, r->seed, r->status,
                       md_escape(r->error.empty() ? "(non-finite value)" : r->error));
    }
  }
  if (!c.incomplete.empty()) {
    s += "\n### Cells missing successful runs\n\n| cell | problem | noise | optimizer | recorded | ok | expected |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const auto& ic : c.incomplete) {
      s += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", ic.cell->index, md_escape(ic.cell->problem),
                       md_escape(ic.cell->noise), md_escape(ic.cell->optimizer), ic.recorded, ic.ok, ic.expected);
    }
  }
  return s;
}

}  // namespace noisebench::reports::detail
