// Markdown, LaTeX (booktabs), CSV and HTML forms of the tables.
#include "text.hpp"

#include <noisebench/reports/tables.hpp>

#include <fmt/format.h>

#include <cmath>

namespace noisebench::reports {

namespace {

using detail::csv_field;
using detail::html_escape;
using detail::latex_escape;
using detail::md_escape;
using detail::num;

enum class Flavour { markdown, latex, html };

std::string cell_text(const TableCell& c, Flavour f) {
  if (!c.present) return "";
  std::string body = c.n > 0 ? num(c.mean) + "/" + num(c.std) : std::string("-");
  if (f == Flavour::latex) body = latex_escape(body);
  if (c.best) {
    body = f == Flavour::markdown ? "**" + body + "**"
           : f == Flavour::latex  ? "\\textbf{" + body + "}"
                                  : "<strong>" + body + "</strong>";
  }
  if (c.significant) {
    body += f == Flavour::latex ? "$^\\dagger$" : f == Flavour::html ? "<sup>\u2020</sup>" : "\u2020";
  }
  if (c.n < c.expected) {
    const std::string missing = fmt::format("({}/{})", c.n, c.expected);
    body += f == Flavour::html ? " <span class=\"missing\">" + missing + "</span>" : " " + missing;
  }
  return body;
}

std::string row_head(const ComparisonTable& t) { return t.row_axis == "noise" ? "noise" : "problem"; }

}  // namespace

std::string to_markdown(const ComparisonTable& t) {
  std::string s = fmt::format("| {} |", row_head(t));
  for (const auto& c : t.columns) s += fmt::format(" {} |", md_escape(c));
  s += "\n|---|";
  for (std::size_t i = 0; i < t.columns.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& row : t.rows) {
    s += "| " + md_escape(row.label) + " |";
    for (const auto& c : row.cols) s += fmt::format(" {} |", md_escape(cell_text(c, Flavour::markdown)));
    s += "\n";
  }
  return s + "\n" + table_note(t) + "\n";
}

std::string to_latex(const ComparisonTable& t) {
  std::string s = "% requires \\usepackage{booktabs}\n\\begin{table}[htbp]\n\\centering\n";
  s += fmt::format("\\caption{{{}}}\n", latex_escape(t.title));
  s += "\\begin{tabular}{l" + std::string(t.columns.size(), 'r') + "}\n\\toprule\n";
  s += latex_escape(row_head(t));
  for (const auto& c : t.columns) s += " & " + latex_escape(c);
  s += " \\\\\n\\midrule\n";
  for (const auto& row : t.rows) {
    s += latex_escape(row.label);
    for (const auto& c : row.cols) s += " & " + cell_text(c, Flavour::latex);
    s += " \\\\\n";
  }
  std::string note = latex_escape(table_note(t));
  // The dagger of the note, escaped as text above, reads better as math.
  for (std::size_t pos; (pos = note.find("\u2020")) != std::string::npos;) note.replace(pos, 3, "$\\dagger$");
  s += "\\bottomrule\n\\end{tabular}\n\\par\\smallskip{\\footnotesize " + note + "}\n\\end{table}\n";
  return s;
}

std::string to_csv(const ComparisonTable& t) {
  std::string s = fmt::format("{},optimizer,cell,n,expected,failed,mean,std,best,significant,p,p_holm\n", row_head(t));
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.cols.size(); ++c) {
      const auto& tc = row.cols[c];
      if (!tc.present) continue;
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(row.label), csv_field(t.columns[c]), tc.cell,
                       tc.n, tc.expected, tc.failed, tc.n > 0 ? detail::full(tc.mean) : "",
                       tc.n > 0 ? detail::full(tc.std) : "", tc.best ? 1 : 0, tc.significant ? 1 : 0,
                       tc.tested ? detail::full(tc.p) : "", tc.tested ? detail::full(tc.p_holm) : "");
    }
  }
  return s;
}

std::string to_html(const ComparisonTable& t) {
  std::string s = "<table>\n<thead><tr><th>" + html_escape(row_head(t)) + "</th>";
  for (const auto& c : t.columns) s += "<th>" + html_escape(c) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    s += "<tr><th>" + html_escape(row.label) + "</th>";
    for (const auto& c : row.cols) {
      std::string title;
      if (c.tested) title = fmt::format(" title=\"p = {}, Holm-adjusted p = {}\"", num(c.p, 3), num(c.p_holm, 3));
      s += "<td" + title + ">" + cell_text(c, Flavour::html) + "</td>";
    }
    s += "</tr>\n";
  }
  return s + "</tbody>\n</table>\n<p class=\"note\">" + html_escape(table_note(t)) + "</p>\n";
}

namespace {
std::string rank_note(const RankTable& r) {
  return fmt::format(
      "Average rank of each algorithm by mean assessed value (1 = best; ties share the mean rank) over the {} of {} "
      "table rows in which every algorithm has a successful run.",
      r.rows_used, r.rows_total);
}
}  // namespace

std::string to_markdown(const RankTable& r) {
  std::string s = "| algorithm | average rank |\n|---|---|\n";
  for (std::size_t i = 0; i < r.columns.size(); ++i) {
    s += fmt::format("| {} | {} |\n", md_escape(r.columns[i]), num(r.mean_rank[i], 3));
  }
  return s + "\n" + rank_note(r) + "\n";
}

std::string to_latex(const RankTable& r) {
  std::string s = "% requires \\usepackage{booktabs}\n\\begin{table}[htbp]\n\\centering\n\\caption{Average ranks}\n";
  s += "\\begin{tabular}{lr}\n\\toprule\nalgorithm & average rank \\\\\n\\midrule\n";
  for (std::size_t i = 0; i < r.columns.size(); ++i) {
    s += fmt::format("{} & {} \\\\\n", latex_escape(r.columns[i]), num(r.mean_rank[i], 3));
  }
  return s + "\\bottomrule\n\\end{tabular}\n\\par\\smallskip{\\footnotesize " + latex_escape(rank_note(r)) +
         "}\n\\end{table}\n";
}

std::string to_csv(const RankTable& r) {
  std::string s = "optimizer,average_rank,rows_used,rows_total\n";
  for (std::size_t i = 0; i < r.columns.size(); ++i) {
    s += fmt::format("{},{},{},{}\n", csv_field(r.columns[i]),
                     std::isnan(r.mean_rank[i]) ? std::string() : detail::full(r.mean_rank[i]), r.rows_used,
                     r.rows_total);
  }
  return s;
}

std::string to_html(const RankTable& r) {
  std::string s = "<table>\n<thead><tr><th>algorithm</th><th>average rank</th></tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < r.columns.size(); ++i) {
    s += "<tr><th>" + html_escape(r.columns[i]) + "</th><td>" + num(r.mean_rank[i], 3) + "</td></tr>\n";
  }
  return s + "</tbody>\n</table>\n<p class=\"note\">" + html_escape(rank_note(r)) + "</p>\n";
}

}  // namespace noisebench::reports
