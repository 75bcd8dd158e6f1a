// The options that `drnsim run`, `experiment` and `sweep` share (--set, --out, --threads,
// --mc, --quiet): declared once, with the same names, and checked the same way, so that a bad
// value is an error naming the option instead of a silent default.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace drnsim::cli {

struct CommonOptions {
  std::vector<std::string> sets;  ///< --set key=value, in order
  std::string out;                ///< --out DIR ("" = the command's default)
  int threads = 0;                ///< --threads N (0 = all cores)
  int mc = 0;                     ///< --mc N (0 = the config's mc_runs)
  bool quiet = false;             ///< --quiet
};

/// Declares --set, --out, --threads and --quiet on `cmd` with the given help texts.
void AddSetOutThreadsQuiet(CLI::App* cmd, CommonOptions& o, const std::string& set_help,
                           const std::string& out_help, const std::string& threads_help);
/// Declares --mc with the given help text.
void AddMc(CLI::App* cmd, CommonOptions& o, const std::string& help);

/// Throws InputError naming --threads (< 0) or --mc (< 0); 0 means "the default" for both.
void ValidateCommonOptions(const CommonOptions& o);

}  // namespace drnsim::cli
