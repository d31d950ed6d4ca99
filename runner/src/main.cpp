// noisebench: run, validate, list, describe (and more) from the command line.
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/version.hpp>

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <filesystem>

namespace noisebench::cli {

std::unique_ptr<Registry> Globals::registry() const {
  auto reg = std::make_unique<Registry>();
  std::vector<std::filesystem::path> dirs(plugin_dirs.begin(), plugin_dirs.end());
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(d, ec)) {
      throw ConfigError(fmt::format("--plugin-dir: {} must be an existing directory", d.string()));
    }
  }
  reg->load_search_path(dirs);
  return reg;
}

}  // namespace noisebench::cli

int main(int argc, char** argv) {
  using namespace noisebench::cli;
  Globals g;
  for (int i = 0; i < argc; ++i) g.argv.emplace_back(argv[i]);

  CLI::App app{"noisebench: benchmark optimizers under noisy evaluations", "noisebench"};
  app.set_version_flag("--version", std::string(noisebench::kSdkVersion));
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--plugin-dir", g.plugin_dirs, "extra directory to load plugins from (repeatable)");
  app.add_flag("-q,--quiet", g.quiet, "no progress output");

  add_run_command(app, g);
  add_merge_command(app, g);
  add_validate_command(app, g);
  add_list_command(app, g);
  add_describe_command(app, g);
  add_check_plugin_command(app, g);
  add_report_command(app, g);
  add_export_command(app, g);
  add_bench_command(app, g);
  add_replay_command(app, g);
  add_evaluate_command(app, g);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "noisebench: error: %s (see noisebench --help)\n", e.what());
    return kExitUsage;
  } catch (const noisebench::ConfigError& e) {
    std::fprintf(stderr, "noisebench: error: %s\n", e.what());
    return kExitUsage;
  } catch (const noisebench::PluginLoadError& e) {
    std::fprintf(stderr, "noisebench: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be used (permissions, a read-only
    // disk, a name too long, a file where a directory should be) is a user
    // error; anything else stays internal.
    const int err = e.code().value();
    if (e.code().category() == std::system_category() || e.code().category() == std::generic_category()) {
      if (err == EACCES || err == EPERM || err == EROFS || err == ENOSPC || err == EDQUOT || err == ENAMETOOLONG ||
          err == ENOTDIR || err == EISDIR || err == EEXIST || err == ELOOP || err == ENOENT) {
        std::fprintf(stderr, "noisebench: error: %s\n", e.what());
        return kExitUsage;
      }
    }
    std::fprintf(stderr, "noisebench: internal error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "noisebench: internal error: %s\n", e.what());
    return 3;
  }
  return g.exit_code;
}
