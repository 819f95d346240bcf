// A stop asked for by a signal (SIGINT, SIGTERM, ... kStopSignals). The command line's handler sets it (without SA_RESTART,
// so a blocking read returns EINTR); long loops, in loading as in running, poll it and end cleanly.
#pragma once

#include <atomic>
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

// The signals that end a process by default and that a user, a terminal, a scheduler or a resource limit
// can send (signal(7)): each asks for the clean stop SIGINT gets (docs/reliability.md, the signal table).
// SIGPIPE and SIGXFSZ are caught too, with nothing to do: the write that raised them then fails (EPIPE,
// EFBIG) and is handled as every failed write is. SIGKILL and SIGSTOP cannot be caught; the program-error
// signals (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS) keep their default.
inline constexpr int kStopSignals[] = {SIGHUP,  SIGINT,    SIGQUIT, SIGTERM, SIGUSR1, SIGUSR2, SIGALRM,
                                       SIGVTALRM, SIGPROF, SIGXCPU, SIGPWR,  SIGIO,   SIGSTKFLT};
inline constexpr int kWriteSignals[] = {SIGPIPE, SIGXFSZ};

// One of kStopSignals, or a real-time signal (SIGRTMIN..SIGRTMAX, not constants: they are stop signals too).
bool is_stop_signal(int signo);
// "SIGTERM", "SIGXCPU", ... ("signal N" for one without a name).
std::string signal_name(int signo);

// Steps begun by the run loop, and whether one is being computed: the command line's watchdog ends a
// process whose step has not ended kStuckStepSeconds after a stop signal (a plugin that never returns).
extern std::atomic<long> steps_begun;
extern std::atomic<bool> in_step;
inline constexpr double kStuckStepSeconds = 10.0;

// Throws Interrupted, saying what was stopped, if a stop signal has arrived.
inline void throw_if_interrupted(const char* doing) {
  if (stop_signal != 0) throw Interrupted("stopped by " + signal_name(stop_signal) + " while " + doing);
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
