// The commands of the command line, each in a file of its own that registers itself here: its subcommand,
// its flags and what it does. main.cpp parses, runs the chosen one and turns errors into exit statuses.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace tubeswarm::cli {

// What a command does once its flags are parsed; its exit status.
using CommandAction = std::function<int()>;

struct CommandSpec {
  int order;         // where it stands in --help and in the list of commands
  bool listed;       // named in "the commands are ..." (sweep-task, which Slurm runs, is not)
  // Adds the subcommand and its flags to the app; returns it and its action (which reads the flags).
  std::function<std::pair<CLI::App*, CommandAction>(CLI::App& app)> add;
};

// Registers a command (from a namespace-scope initializer of its file); returns true.
bool register_command(CommandSpec spec);
// Every registered command, by order.
std::vector<CommandSpec> registered_commands();

}  // namespace tubeswarm::cli
