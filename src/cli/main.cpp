// tubeswarm: the command line. Thin: the stop signals, the commands (each in its own file, cli/command.hpp),
// and the exit status of every error.
#include <chrono>
#include <csignal>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "base/interrupt.hpp"
#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "load/scene_error.hpp"
#include "run/output.hpp"

namespace tubeswarm::cli {

namespace {

void on_stop_signal(int signo) {
  if (stop_signal == 0) stop_signal = signo;  // the first names the stop
}
void on_write_signal(int) {}  // the write that raised it fails instead (EPIPE, EFBIG)

// A step that has not ended kStuckStepSeconds after a stop signal (a plugin that never returns) cannot be
// stopped cleanly: the process says so and exits 128 + the signal, its outputs unpublished (their
// temporaries are cleared by the next command in the folder).
void watch_for_stuck_steps() {
  std::thread([] {
    while (stop_signal == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const int signo = stop_signal;
    const long step = steps_begun.load();
    std::this_thread::sleep_for(std::chrono::duration<double>(kStuckStepSeconds));
    if (!in_step.load() || steps_begun.load() != step) return;  // the step ended: the stop is the run's
    const std::string line = "tubeswarm: a step did not end within " + std::to_string(static_cast<int>(kStuckStepSeconds)) +
                             " s of " + signal_name(signo) + " (a controller plugin that does not return?): exiting " +
                             "without publishing the run's outputs\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
    ::_exit(128 + signo);
  }).detach();
}

void install_stop_handlers() {
  watch_for_stuck_steps();
  struct sigaction action {};
  sigemptyset(&action.sa_mask);  // no SA_RESTART: a blocking read or wait returns EINTR and sees the stop
  action.sa_handler = on_stop_signal;
  for (int signo : kStopSignals) sigaction(signo, &action, nullptr);
  for (int signo = SIGRTMIN; signo <= SIGRTMAX; ++signo) sigaction(signo, &action, nullptr);
  action.sa_handler = on_write_signal;  // a handler, not SIG_IGN, so that children start with the default
  for (int signo : kWriteSignals) sigaction(signo, &action, nullptr);
}

// "run, render, ... and bench": the commands a user may name.
std::string command_list(const std::vector<CommandSpec>& specs, const std::vector<CLI::App*>& apps) {
  std::vector<std::string> names;
  for (size_t k = 0; k < specs.size(); ++k)
    if (specs[k].listed) names.push_back(apps[k]->get_name());
  std::string list;
  for (size_t k = 0; k < names.size(); ++k) list += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
  return list;
}

// A CLI11 parse error in the words of other bad input: "command line (--jobs): expected ...", with where
// --help is.
std::string parse_error_text(const CLI::App& app, const CLI::ParseError& e) {
  std::string what = e.what();
  std::string flag;
  if (what.rfind("--", 0) == 0 && what.find(": ") != std::string::npos) {
    flag = what.substr(0, what.find(": "));
    what = what.substr(flag.size() + 2);
  }
  if (what.rfind(": ", 0) == 0) what.erase(0, 2);  // a hidden option's empty name
  const std::string unexpected = "The following argument was not expected: ";
  if (what.rfind(unexpected, 0) == 0) what = "unknown option or extra argument '" + what.substr(unexpected.size()) + "'";
  std::string command = "tubeswarm";
  for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
  return "command line" + (flag.empty() ? "" : " (" + flag + ")") + ": " + what + " (" + command + " --help)";
}

}  // namespace

int run_command_line(int argc, const char* const* argv) {
  CLI::App app{
      "tubeswarm: robot swarms through virtual tubes under the flow-adaptive distribution controller\n"
      "(Zhang et al. 2025), on Box2D disc robots whose contacts check the controller's safety.",
      "tubeswarm"};
  app.set_version_flag("--version", "tubeswarm " TUBESWARM_VERSION);
  app.require_subcommand(1);
  const std::vector<CommandSpec> specs = registered_commands();
  std::vector<CLI::App*> apps;
  std::vector<CommandAction> actions;
  for (const CommandSpec& spec : specs) {
    auto [cmd, action] = spec.add(app);
    apps.push_back(cmd);
    actions.push_back(std::move(action));
  }

  if (argc > 1 && argv[1][0] != '-') {  // name an unknown command, rather than CLI11's "A subcommand is required"
    const std::string command = argv[1];
    bool known = false;
    for (const CLI::App* sub : apps) known = known || sub->get_name() == command;
    if (!known) {
      std::cerr << "tubeswarm: unknown command '" << command << "'; the commands are " << command_list(specs, apps)
                << " (tubeswarm --help)\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tubeswarm: " << parse_error_text(app, e) << "\n";
    return kBadInput;
  }

  try {
    for (size_t k = 0; k < apps.size(); ++k)
      if (*apps[k]) return actions[k]();
  } catch (const SceneError& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  } catch (const OutputWriteError& e) {
    std::cerr << "tubeswarm: " << e.what() << "; the run's files were taken back, nothing was published\n";
    return kOutputFailed;
  } catch (const Interrupted& e) {
    std::cerr << "tubeswarm: " << e.what() << "; nothing was written\n";
    return 128 + stop_signal;
  } catch (const std::exception& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  }
  return 0;
}

}  // namespace tubeswarm::cli

int main(int argc, char** argv) {
  tubeswarm::cli::install_stop_handlers();
  if (::isatty(STDERR_FILENO)) tubeswarm::cli::show_load_progress();
  return tubeswarm::cli::run_command_line(argc, argv);
}
