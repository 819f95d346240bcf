#include "base/interrupt.hpp"

#include <cstring>

namespace tubeswarm {

volatile std::sig_atomic_t stop_signal = 0;
std::atomic<long> steps_begun{0};
std::atomic<bool> in_step{false};

bool is_stop_signal(int signo) {
  for (int s : kStopSignals)
    if (s == signo) return true;
  return signo >= SIGRTMIN && signo <= SIGRTMAX;  // real-time signals end a process by default too
}

std::string signal_name(int signo) {
  if (signo >= SIGRTMIN && signo <= SIGRTMAX) return "SIGRTMIN+" + std::to_string(signo - SIGRTMIN);
  const char* abbrev = ::sigabbrev_np(signo);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(signo);
}
void (*progress_hook)(const char* doing, long done, long total) = nullptr;

}  // namespace tubeswarm
