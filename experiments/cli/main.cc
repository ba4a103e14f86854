// ttlab: the command-line front end. Subcommands register themselves (experiments/cli/subcommand.h);
// this file only builds the CLI11 tree, dispatches, and maps errors to exit codes:
// 0 success, 1 runtime failure, 2 bad config or bad arguments.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>
#include <sstream>

#include "experiments/harness/config_tree.h"
#include "experiments/cli/interrupt.h"
#include "experiments/cli/subcommand.h"
#include "experiments/harness/cancel.h"

namespace {

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::istringstream in(path);
  for (std::string part; in >> part;) parts.push_back(part);
  return parts;
}

// Builds the command tree, parses and runs the chosen command; its exceptions propagate, except
// those of an interrupted command.
int dispatch(int argc, char** argv) {
  using namespace ttlab::experiments;
  CLI::App app{"ttlab: a robot table tennis lab for the probabilistic trajectory models of "
               "Gomez-Gonzalez (2020). Run `ttlab <command> --help` for each command."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every command");
  std::map<std::string, CLI::App*> groups;
  std::vector<std::pair<CLI::App*, SubcommandAction>> actions;
  for (const SubcommandInfo& info : SubcommandRegistry::instance().all()) {
    const std::vector<std::string> parts = splitPath(info.path);
    CLI::App* parent = &app;
    std::string prefix;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      prefix += (prefix.empty() ? "" : " ") + parts[i];
      auto it = groups.find(prefix);
      if (it == groups.end()) {
        CLI::App* group = parent->add_subcommand(parts[i], subcommandGroupHelp(prefix));
        group->require_subcommand(1);
        it = groups.emplace(prefix, group).first;
      }
      parent = it->second;
    }
    CLI::App* sub = parent->add_subcommand(parts.back(), info.help);
    actions.emplace_back(sub, info.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const std::exception& e) {
      if (!stopRequested()) throw;
      // Whatever a polling loop threw, the stop request is why it ended.
      std::fprintf(stderr, "ttlab: interrupted: %s\n", e.what());
      return interruptedExitCode();
    }
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const ttlab::experiments::ConfigError& e) {
    std::fprintf(stderr, "ttlab: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ttlab: error: %s\n", e.what());
    return 1;
  }
}
