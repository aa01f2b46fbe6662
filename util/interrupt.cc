#include "util/interrupt.h"

#include <csignal>
#include <string>

namespace gaitlab {

namespace {

volatile std::sig_atomic_t g_signal = 0;  // the signal that came, 0 for none

extern "C" void on_interrupt(int signal) {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_signal = signal;
}

}  // namespace

CatchInterrupts::CatchInterrupts() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

CatchInterrupts::~CatchInterrupts() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool interrupted() {
  return g_signal != 0;
}

void throw_if_interrupted() {
  if (g_signal != 0) {
    throw InterruptedError(std::string("interrupted by ") +
                           (g_signal == SIGINT ? "SIGINT" : "SIGTERM"));
  }
}

}  // namespace gaitlab
