#include "experiments/cli/subcommand.h"

#include <map>
#include <stdexcept>

namespace ttlab::experiments {

SubcommandRegistry& SubcommandRegistry::instance() {
  static SubcommandRegistry registry;
  return registry;
}

bool SubcommandRegistry::add(SubcommandInfo info) {
  for (const SubcommandInfo& existing : infos_) {
    if (existing.path == info.path) {
      throw std::logic_error("subcommand '" + info.path + "' registered twice");
    }
  }
  infos_.push_back(std::move(info));
  return true;
}

namespace {
std::map<std::string, std::string>& groupHelp() {
  static std::map<std::string, std::string> help;
  return help;
}
}  // namespace

bool registerSubcommandGroup(const std::string& path, const std::string& help) {
  groupHelp()[path] = help;
  return true;
}

std::string subcommandGroupHelp(const std::string& path) {
  const auto it = groupHelp().find(path);
  return it == groupHelp().end() ? "" : it->second;
}

}  // namespace ttlab::experiments
