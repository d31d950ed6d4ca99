// What every subcommand of the noisebench command shares: the global
// options, the exit codes, and the output-directory check of the commands
// that write files. Each command is a function in its own header beside its
// source (commands/<command>.hpp), taking the parsed options of that command
// and returning the exit code; main.cpp only parses the command line into
// those options. Configuration errors are thrown as ConfigError (or
// PluginLoadError) and main turns them into a one-line message and exit 2.
#pragma once

#include <noisebench/loader.hpp>
#include <noisebench/matrix.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace noisebench::cli {

/// Exit codes of the noisebench command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunsFailed = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

/// Options shared by every subcommand.
struct Globals {
  std::vector<std::string> plugin_dirs;
  bool quiet = false;
  std::vector<std::string> argv;  ///< the command line, for the manifest

  /// Loads every plugin on the search path (--plugin-dir first).
  std::unique_ptr<Registry> registry() const;
};

/// Matrix::load, and the values of the matrix's `report` section checked as
/// `noisebench report` will read them: a bad one is refused before any run,
/// not after the last.
Matrix load_matrix(const std::string& file, const Registry& registry, const MatrixLimits& limits = {});

/// Checks an output directory a command writes files into (report, export):
/// a directory (created if missing), writable, and without symbolic links
/// inside it. ConfigError naming `command` and the path otherwise.
void check_output_dir(const std::filesystem::path& dir, const std::string& command);

}  // namespace noisebench::cli
