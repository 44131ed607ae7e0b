#include "cli/app.hpp"

#include <unistd.h>

#include <optional>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli/commands.hpp"
#include "formats/case_file.hpp"
#include "formats/errors.hpp"

namespace slidewave::cli {

namespace {

// The common options as typed on the command line. They are accepted before and after the
// subcommand (`slidewave -v run case.toml` and `slidewave run -v case.toml`), so each App
// gets its own copy and merge() combines them.
struct CommonFlags {
  int verbose = 0;
  bool quiet = false;
  std::string log_level;
  std::string progress;
  bool overwrite = false;

  void merge(const CommonFlags& other) {
    verbose += other.verbose;
    quiet = quiet || other.quiet;
    if (!other.log_level.empty()) log_level = other.log_level;
    if (!other.progress.empty()) progress = other.progress;
    overwrite = overwrite || other.overwrite;
  }
};

void add_common_options(CLI::App& app, CommonFlags& flags) {
  app.add_flag("-v,--verbose", flags.verbose,
               "More messages on stderr: -v adds information, -vv debugging, -vvv tracing "
               "(default: warnings and errors only)");
  app.add_flag("-q,--quiet", flags.quiet, "Errors only; no progress display unless --progress is given");
  app.add_option("--log-level", flags.log_level,
                 "Log level, overriding -v/-q: trace, debug, info, warning, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warning", "warn", "error", "critical", "off"}))
      ->option_text("LEVEL");
  app.add_option("--progress", flags.progress,
                 "Progress display of long stages: auto (a bar on a terminal, a plain line every "
                 "10 s otherwise), always (the bar even without a terminal), never. Default: auto")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->option_text("auto|always|never");
  app.add_flag("--overwrite", flags.overwrite,
               "Replace existing output files (default: refuse, exit code 3, nothing written)");
}

spdlog::level::level_enum log_level_of(const CommonFlags& flags) {
  if (!flags.log_level.empty()) {
    if (flags.log_level == "warning") return spdlog::level::warn;
    return spdlog::level::from_str(flags.log_level);
  }
  if (flags.quiet) return spdlog::level::err;
  switch (flags.verbose) {
    case 0: return spdlog::level::warn;  // quiet by default, like the GDAL utilities
    case 1: return spdlog::level::info;
    case 2: return spdlog::level::debug;
    default: return spdlog::level::trace;
  }
}

// One logger to stderr (stdout stays for results: `info --json`, `validate`'s verdict).
// It is made fresh for each command line and becomes spdlog's default, replacing the last
// one: not registered under a name of its own (stderr_color_mt), which a second command
// line in the same process (a test, a library caller) would find taken.
void set_up_logging(spdlog::level::level_enum level) {
  auto logger = std::make_shared<spdlog::logger>("slidewave", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  // On a terminal, a message may come while a progress bar is drawn: "\r\033[K" first
  // clears the bar's line, the message takes it, and the bar redraws below on its next update.
  const bool terminal = isatty(STDERR_FILENO) != 0;
  logger->set_pattern(terminal ? "\r\033[K%^%l%$: %v" : "%l: %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
}

GlobalOptions global_options_of(const CommonFlags& flags) {
  GlobalOptions options;
  options.overwrite = flags.overwrite;
  if (flags.progress == "always")
    options.progress = ProgressMode::always;
  else if (flags.progress == "never" || (flags.progress.empty() && flags.quiet))
    options.progress = ProgressMode::never;
  else
    options.progress = ProgressMode::automatic;
  return options;
}

int report(const formats::InputError& error) {
  for (const auto& d : error.diagnostics()) spdlog::error("{}", d.to_string());
  if (error.diagnostics().empty()) spdlog::error("{}", error.what());
  return exit_code::invalid_input;
}

// A command's exit code, or the code of what it threw: 3 for bad input (every problem
// logged), 1 for any other failure.
template <class Command>
int with_exit_codes(Command&& command) {
  try {
    return std::forward<Command>(command)();
  } catch (const formats::InputError& e) {
    return report(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return exit_code::failure;
  } catch (...) {
    // A library threw something that is not a std::exception: still a runtime failure.
    spdlog::error("unexpected error (a non-standard exception)");
    return exit_code::failure;
  }
}

// `run`'s own options and the help on checkpoints and exit codes.
void add_run_options(CLI::App& run, RunOptions& run_options) {
  run.add_flag("--restart", run_options.restart,
               "Continue from run/checkpoint.h5 instead of starting at t = 0: monitors, envelopes and snapshots "
               "go on as if the run had never stopped (same bytes as an uninterrupted run with the same threads)");
  run.footer(
      "Checkpoints (run/checkpoint.h5, replaced atomically) are written every [output] checkpoint_interval of "
      "simulated time, at the end, when the run diverges and on Ctrl-C / SIGTERM.\n"
      "Exit codes: 0 done; 1 runtime or numerical failure (diverged: the message names the time, the worst node's "
      "position and material, and the checkpoint holds the last good step; disk full or unwritable run/: the "
      "message names the file, nothing is left half-written); 2 usage error; 3 invalid case or input data, or a "
      "missing, damaged or truncated checkpoint with --restart; 130 stopped by Ctrl-C (SIGINT), 143 stopped by "
      "SIGTERM, both after writing the checkpoint: continue with --restart. docs/restart.md has the details.");
  run.add_option("--end-time", run_options.end_time, "Simulated time to stop at, in s (overrides [solver] end_time)")
      ->check(CLI::PositiveNumber)
      ->option_text("SECONDS");
  run.add_option("--threads", run_options.threads, "Worker threads; 0 = all cores (overrides [solver] threads)")
      ->check(CLI::NonNegativeNumber)
      ->option_text("N");
}

std::string version_text() {
  return std::string("slidewave ") + SLIDEWAVE_VERSION +
         "\nLicence GPL-3.0-or-later: this is free software; you are free to change and redistribute it.";
}

}  // namespace

int run_command_line(int argc, char** argv) {
  CLI::App app{"slidewave: landslide-generated impulse waves on real terrain with the Particle "
               "Finite Element Method.\nStages: validate -> prep -> run -> post, each reading case.toml.",
               "slidewave"};
  app.set_version_flag("--version", version_text(), "Print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success; 1 runtime or numerical failure (a diverged run, a full disk); 2 usage error; "
      "3 invalid case file or input data (a damaged checkpoint too); 130 / 143 `run` stopped by Ctrl-C / SIGTERM "
      "(checkpoint written).\n"
      "Each subcommand has its own --help. The case file is documented in docs/case-file.md.");

  CommonFlags top_flags;
  add_common_options(app, top_flags);

  struct Subcommand {
    CLI::App* app;
    CommonFlags flags;
  };
  std::vector<std::unique_ptr<Subcommand>> subcommands;
  std::filesystem::path case_file;
  auto add_subcommand = [&](const char* name, const char* description) {
    auto sub = std::make_unique<Subcommand>();
    sub->app = app.add_subcommand(name, description);
    add_common_options(*sub->app, sub->flags);
    subcommands.push_back(std::move(sub));
    return subcommands.back()->app;
  };
  auto add_case_file = [&](CLI::App* sub) {
    sub->add_option("case", case_file, "The case file (case.toml); its folder holds build/, run/, out/")
        ->required()
        ->option_text("CASE.toml");
  };

  auto* validate = add_subcommand(
      "validate", "Check the case file and its input data; report every problem at once (exit 3 if any)");
  add_case_file(validate);

  auto* prep = add_subcommand("prep", "Rasters/vectors or .geo -> build/mesh.msh, build/georef.json, build/prep_report.json");
  add_case_file(prep);

  RunOptions run_options;
  auto* run = add_subcommand("run", "Run the PFEM solver on build/ -> run/ (snapshots, run.xdmf, monitors, envelopes)");
  add_case_file(run);
  add_run_options(*run, run_options);

  auto* post = add_subcommand("post", "Results in run/ -> out/ (GeoTIFF maps, runup line, NetCDF sections and probes, plots)");
  add_case_file(post);

  std::filesystem::path info_file;
  bool info_json = false;
  auto* info = add_subcommand("info", "Summary of a file of the pipeline (case.toml, JSON, ...)");
  info->add_option("file", info_file, "The file to describe")->required()->option_text("FILE");
  info->add_flag("--json", info_json, "Machine-readable output (JSON on stdout)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? exit_code::ok : exit_code::usage;
  }

  CommonFlags flags = top_flags;
  for (const auto& sub : subcommands)
    if (sub->app->parsed()) flags.merge(sub->flags);
  set_up_logging(log_level_of(flags));
  const GlobalOptions options = global_options_of(flags);

  return with_exit_codes([&] {
    if (validate->parsed()) return cmd_validate(case_file, flags.quiet);
    if (info->parsed()) return cmd_info(info_file, info_json);
    // The stages start from a validated case: bad input is reported before any long work.
    const formats::CaseConfig config = formats::load_case(case_file);
    if (prep->parsed()) return cmd_prep(config, options);
    if (run->parsed()) return cmd_run(config, run_options, options);
    if (post->parsed()) return cmd_post(config, options);
    return exit_code::usage;
  });
}

}  // namespace slidewave::cli
