#include "io/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace wetbed::io {

namespace {
volatile std::sig_atomic_t received = 0;
std::atomic<bool> installed{false};

extern "C" void on_signal(int sig) { received = sig; }
}  // namespace

void install_interrupt_handlers() {
  if (installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return received; }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace wetbed::io
