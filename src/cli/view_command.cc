#include "view_command.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "drnsim/core/error.h"
#include "drnsim/viewer/run_dir.h"
#include "drnsim/viewer/site.h"

namespace drnsim::cli {
namespace fs = std::filesystem;

namespace {
struct ViewArgs {
  std::string run_dir;
  std::string out;
  int episode = -1;
  int run = -1;
};
}  // namespace

void AddViewCommand(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* view = app.add_subcommand(
      "view",
      "Write a static replay site of a run directory (open its index.html from disk): the "
      "building, trajectories with a time slider, radar beams, belief maps, SR and IS curves");
  view->add_option("RUN_DIR", args->run_dir, "a directory written by drnsim run")->required();
  view->add_option("--out", args->out, "site directory (default: RUN_DIR/view)");
  view->add_option("--episode", args->episode,
                   "episode to show (1-based; default and only recorded one: the last)");
  view->add_option("--run", args->run,
                   "Monte Carlo run to show (default and only recorded one: 0)");
  view->callback([args] {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string out =
        args->out.empty() ? (fs::path(args->run_dir) / "view").string() : args->out;
    viewer::RunData data;
    try {
      data = viewer::ReadRunDir(args->run_dir, {args->episode, args->run});
    } catch (const InputError& e) {
      // Leave a page that says what is wrong, then fail (exit code 2).
      try {
        viewer::WriteErrorSite(out, e.what());
        fmt::print(stderr, "drnsim view: wrote an error page to {}\n",
                   (fs::path(out) / "index.html").string());
      } catch (const std::exception&) {
        // The output directory is not writable either; the message below is what remains.
      }
      throw;
    }
    const viewer::SiteReport r = viewer::WriteSite(data, out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& note : data.notes) fmt::print(stderr, "drnsim view: note: {}\n", note);
    fmt::print(
        "{} ({} mode, run {}, episode {}, {} UAVs x {} steps): {} data files, {:.1f} kB, "
        "{:.2f} s\n",
        fs::absolute(r.index_html).lexically_normal().string(), data.flight ? "flight" : "grid",
        data.run, data.episode, data.uavs, data.steps, r.arrays, r.data_bytes / 1e3, s);
  });
}

}  // namespace drnsim::cli
