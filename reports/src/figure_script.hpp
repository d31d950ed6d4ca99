// Writing one gnuplot figure: its data file and script (internal header).
#pragma once

#include <noisebench/reports/figures.hpp>

#include <string>
#include <vector>

namespace noisebench::reports::detail {

/// What a figure's script says, besides the common preamble.
struct PlotSpec {
  std::string id;  ///< file stem
  std::string title, xlabel, ylabel;
  bool logy = false;
  std::vector<std::string> setup;    ///< extra gnuplot commands before `plot`
  std::vector<std::string> clauses;  ///< plot clauses; "DATA" stands for the data file's name
};

/// A gnuplot single-quoted string literal.
std::string gp_quote(const std::string& s);

/// Writes `data` to figures/<id>.dat and the script to figures/<id>.gp and
/// returns the figure's record (not yet rendered).
Figure write_plot(const std::filesystem::path& report_dir, const PlotSpec& spec, const std::string& data,
                  const FigureOptions& options, const std::string& png_terminal);

/// The PNG terminal to write: "pngcairo" when gnuplot has it (or when not rendering), else "png".
std::string png_terminal(const FigureOptions& o);

/// `o.processes`, or the machine's cores when it is 0.
unsigned gnuplot_processes(const FigureOptions& o);

/// Renders `figs` (scripts in `report_dir`/figures) with gnuplot_processes(o)
/// gnuplot processes side by side; sets `rendered`/`error` and appends
/// problems to `notes`. The files are the same whatever the number.
void render_figures(std::vector<Figure>& figs, const std::filesystem::path& report_dir, const FigureOptions& o,
                    std::vector<std::string>& notes);

/// True when every value is positive and they span more than two decades (a ratio above 100).
bool spans_decades(const std::vector<double>& values);

}  // namespace noisebench::reports::detail
