#include "interrupt.hpp"

namespace tubeswarm {

volatile std::sig_atomic_t stop_signal = 0;
void (*progress_hook)(const char* doing, long done, long total) = nullptr;

}  // namespace tubeswarm
