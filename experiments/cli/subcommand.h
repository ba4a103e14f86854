// Registry of `ttlab` subcommands. Each area adds its own from its own translation unit:
//
//   TTLAB_REGISTER_SUBCOMMAND("promp train", "Learn a ProMP from demonstrations",
//       [](CLI::App& app) {
//         auto opts = std::make_shared<TrainOptions>();
//         app.add_option("--demos", opts->demos)->required();
//         return [opts] { return trainProMP(*opts); };   // exit code
//       });
//
// A path with spaces ("train detector") nests under a parent created on first use. The returned
// action runs only if its subcommand was chosen. Throwing ConfigError exits with code 2, any other
// exception with code 1; both print "ttlab: error: <what()>".
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ttlab::experiments {

using SubcommandAction = std::function<int()>;
using SubcommandSetup = std::function<SubcommandAction(CLI::App& app)>;

struct SubcommandInfo {
  std::string path;  // "run", "promp train"
  std::string help;
  SubcommandSetup setup;
};

class SubcommandRegistry {
 public:
  static SubcommandRegistry& instance();
  bool add(SubcommandInfo info);
  const std::vector<SubcommandInfo>& all() const { return infos_; }

 private:
  std::vector<SubcommandInfo> infos_;
};

// Help texts of parent commands ("promp", "train"); the last registration wins.
bool registerSubcommandGroup(const std::string& path, const std::string& help);
// The registered help of a parent command, or "" if none.
std::string subcommandGroupHelp(const std::string& path);

}  // namespace ttlab::experiments

#define TTLAB_REGISTER_SUBCOMMAND(path, help, setup)                                     \
  static const bool TTLAB_CONCAT(ttlab_registered_subcommand_, __LINE__) =               \
      ::ttlab::experiments::SubcommandRegistry::instance().add({path, help, setup})

#ifndef TTLAB_CONCAT
#define TTLAB_CONCAT_INNER(a, b) a##b
#define TTLAB_CONCAT(a, b) TTLAB_CONCAT_INNER(a, b)
#endif
