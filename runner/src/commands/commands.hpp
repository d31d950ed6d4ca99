// The runner's subcommands. Each source file src/<command>.cpp defines one
// add_*_command function; main.cpp calls them all. A command's callback sets
// `Globals::exit_code`; configuration errors are thrown as ConfigError (or
// PluginLoadError) and main turns them into a one-line message and exit 2.
#pragma once

#include <noisebench/loader.hpp>

#include <CLI/CLI.hpp>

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
  int exit_code = kExitOk;
  std::vector<std::string> argv;  ///< the command line, for the manifest

  /// Loads every plugin on the search path (--plugin-dir first).
  std::unique_ptr<Registry> registry() const;
};

void add_run_command(CLI::App& app, Globals& g);
void add_merge_command(CLI::App& app, Globals& g);
void add_validate_command(CLI::App& app, Globals& g);
void add_list_command(CLI::App& app, Globals& g);
void add_describe_command(CLI::App& app, Globals& g);
void add_check_plugin_command(CLI::App& app, Globals& g);
void add_report_command(CLI::App&, Globals&);
void add_export_command(CLI::App&, Globals&);
void add_bench_command(CLI::App& app, Globals& g);
void add_replay_command(CLI::App& app, Globals& g);
void add_evaluate_command(CLI::App& app, Globals& g);

}  // namespace noisebench::cli
