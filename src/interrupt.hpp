// A stop asked for by a signal (SIGINT, SIGTERM). The command line's handler sets it (without SA_RESTART,
// so a blocking read returns EINTR); long loops, in loading as in running, poll it and end cleanly.
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace tubeswarm {

// The signal that asked the process to stop, or 0. Signals are process-wide by nature: one variable, defined
// in interrupt.cpp, whichever library (the core, the renderer) or executable reads it.
extern volatile std::sig_atomic_t stop_signal;

// Thrown by work that a stop signal ended before it was done; the command line exits with 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what) {}
};

// Throws Interrupted, saying what was stopped, if a stop signal has arrived.
inline void throw_if_interrupted(const char* doing) {
  if (stop_signal != 0)
    throw Interrupted(std::string("stopped by ") + (stop_signal == SIGINT ? "SIGINT" : "SIGTERM") + " while " + doing);
}

// Where long work before a run (placing and locating a million robots) reports how far it is; the command
// line sets it to print on a terminal. done of total.
extern void (*progress_hook)(const char* doing, long done, long total);

// A long loop's poll: a stop signal ends it (Interrupted), and its progress is reported.
inline void poll_long_work(const char* doing, long done, long total) {
  throw_if_interrupted(doing);
  if (progress_hook) progress_hook(doing, done, total);
}

}  // namespace tubeswarm
