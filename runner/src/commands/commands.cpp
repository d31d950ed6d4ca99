// The global options and the output-directory check shared by the commands.
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/anytime.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace fs = std::filesystem;

namespace noisebench::cli {

std::unique_ptr<Registry> Globals::registry() const {
  auto reg = std::make_unique<Registry>();
  std::vector<fs::path> dirs(plugin_dirs.begin(), plugin_dirs.end());
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) {
      throw ConfigError(fmt::format("--plugin-dir: {} must be an existing directory", d.string()));
    }
  }
  reg->load_search_path(dirs);
  return reg;
}

Matrix load_matrix(const std::string& file, const Registry& registry, const MatrixLimits& limits) {
  Matrix m = Matrix::load(file, registry, limits);
  if (!m.source.contains("report")) return m;
  const reports::AnytimeOptions o = reports::parse_anytime_options(m.source.at("report"), file, {});
  // A fixed budget no run reaches would only repeat the final values.
  std::int64_t largest = 0;
  for (const auto& cell : m.cells) largest = std::max(largest, cell.budget);
  for (std::size_t i = 0; i < o.budgets.size(); ++i) {
    if (o.budgets[i] > largest) {
      throw ConfigError(
          fmt::format("{}: report.budgets must be at most the largest run budget ({}), got {} (at "
                      "/report/budgets/{})",
                      file, largest, o.budgets[i], i));
    }
  }
  return m;
}

void check_output_dir(const fs::path& dir, const std::string& command) {
  // A link given as the output itself is the user's choice; links inside it are refused.
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw ConfigError(fmt::format("{}: --out must be a directory, got a file: {}", command, dir.string()));
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw ConfigError(
        fmt::format("{}: cannot create the output directory {}: {}", command, dir.string(), ec.message()));
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw ConfigError(
        fmt::format("{}: the output directory {} must be writable: {}", command, dir.string(), std::strerror(errno)));
  }
  std::size_t seen = 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (++seen > 100000) break;
    if (it->is_symlink(ec)) {
      throw ConfigError(
          fmt::format("{}: {} is a symbolic link; noisebench does not write through links in an "
                      "output directory: remove it or choose another --out",
                      command, it->path().string()));
    }
  }
}

}  // namespace noisebench::cli
