#include "cli/command.hpp"

#include <algorithm>

namespace tubeswarm::cli {

namespace {

// Filled by the commands' files as the program starts: a function's static, so that it exists before the
// first registration whatever the order the files' initializers run in.
std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> commands;
  return commands;
}

}  // namespace

bool register_command(CommandSpec spec) {
  registry().push_back(std::move(spec));
  return true;
}

std::vector<CommandSpec> registered_commands() {
  std::vector<CommandSpec> commands = registry();
  std::stable_sort(commands.begin(), commands.end(), [](const CommandSpec& a, const CommandSpec& b) { return a.order < b.order; });
  return commands;
}

}  // namespace tubeswarm::cli
