#include "figure_script.hpp"

#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace noisebench::reports::detail {

std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

bool spans_decades(const std::vector<double>& values) {
  double lo = INFINITY, hi = 0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    if (!(v > 0) || !std::isfinite(v)) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi > 0 && hi / lo > 1e2;
}

Figure write_plot(const std::filesystem::path& report_dir, const PlotSpec& spec, const std::string& data,
                  const FigureOptions& options, const std::string& png_terminal) {
  Figure f;
  f.id = spec.id;
  f.title = spec.title;
  f.data = std::filesystem::path("figures") / (spec.id + ".dat");
  f.script = std::filesystem::path("figures") / (spec.id + ".gp");
  f.svg = std::filesystem::path("figures") / (spec.id + ".svg");
  f.png = std::filesystem::path("figures") / (spec.id + ".png");
  write_file_atomically(report_dir / f.data, data);

  const std::string data_name = gp_quote(spec.id + ".dat");
  std::string s = fmt::format(
      "# noisebench figure: {}\n"
      "# Data: {}.dat. Restyle freely, then re-render in this directory with: gnuplot {}.gp\n"
      "reset\n"  // scripts run one after another in one gnuplot: no setting leaks into the next
      "set terminal svg size {},{} dynamic noenhanced font 'Helvetica,12' background rgb 'white'\n"
      "set output {}\n"
      "set encoding utf8\n"
      "set datafile missing 'nan'\n"
      "set title {}\n"
      "set xlabel {}\n"
      "set ylabel {}\n"
      "set grid\n"
      "set key outside right top\n",
      spec.title, spec.id, spec.id, options.width, options.height, gp_quote(spec.id + ".svg"), gp_quote(spec.title),
      gp_quote(spec.xlabel), gp_quote(spec.ylabel));
  if (spec.logy) s += "set logscale y\nset format y '%g'\n";
  for (const auto& line : spec.setup) s += line + "\n";
  std::vector<std::string> clauses;
  for (std::string c : spec.clauses) {
    for (std::size_t pos; (pos = c.find("DATA")) != std::string::npos;) c.replace(pos, 4, data_name);
    clauses.push_back(c);
  }
  if (clauses.empty()) clauses.push_back("NaN notitle");
  s += "plot " + fmt::format("{}", fmt::join(clauses, ", \\\n     ")) + "\n";
  s += fmt::format("set terminal {} size {},{} noenhanced font 'Helvetica,10' background rgb 'white'\n", png_terminal,
                   options.width, options.height);
  s += fmt::format("set output {}\nreplot\nunset output\n", gp_quote(spec.id + ".png"));
  write_file_atomically(report_dir / f.script, s);
  return f;
}

}  // namespace noisebench::reports::detail
