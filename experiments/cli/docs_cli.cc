// `ttlab docs [--check] [--root DIR]`: regenerates the result tables of the Markdown docs from the
// committed result files (experiments/harness/results_docs.h). --check changes nothing and exits
// 1 if any block is out of date, which is how a test keeps the docs true.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "experiments/cli/subcommand.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/results_docs.h"

namespace ttlab::experiments {
namespace {

struct DocsArgs {
  std::string root = ".";
  bool check = false;
};

int runDocs(const DocsArgs& args) {
  if (!std::filesystem::exists(std::filesystem::path(args.root) / "README.md")) {
    throw ConfigError(Location{"--root", 0, 0}, "root",
                      "no README.md in \"" + args.root + "\" (expected the source checkout)");
  }
  const DocsRun run = updateDocs(args.root, args.check);
  int placeholders = 0;
  for (const DocsBlock& block : run.blocks) {
    placeholders += block.placeholder;
    if (block.stale) {
      std::printf("%s:%d: results:%s %s\n", block.file.c_str(), block.line, block.spec.c_str(),
                  args.check ? "is out of date" : "regenerated");
    }
  }
  std::printf("%zu blocks (%d waiting for their result files), %zu files %s\n", run.blocks.size(),
              placeholders, run.changed_files.size(), args.check ? "out of date" : "rewritten");
  if (args.check && !run.changed_files.empty()) {
    std::printf("run `ttlab docs --root %s` to regenerate them\n", args.root.c_str());
    return 1;
  }
  return 0;
}

TTLAB_REGISTER_SUBCOMMAND(
    "docs", "Regenerate the docs' result tables from experiments/results/ (--check: only compare)",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<DocsArgs>();
      app.add_option("--root", args->root, "Source checkout (default: the current folder)");
      app.add_flag("--check", args->check, "Change nothing; exit 1 if a block is out of date");
      return [args] { return runDocs(*args); };
    });

}  // namespace
}  // namespace ttlab::experiments
