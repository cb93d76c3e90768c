#include "io/app/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace wetbed::io {

namespace {
// Lock-free, so the handler may store to it and worker threads read it.
std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<bool> installed{false};

extern "C" void on_signal(int sig) { received.store(sig, std::memory_order_relaxed); }
}  // namespace

void install_interrupt_handlers() {
  if (installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESETHAND: a second Ctrl-C (a run stuck in a step) kills at once;
  // SA_RESTART: system calls the signal interrupts are restarted, not failed with EINTR.
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return received.load(std::memory_order_relaxed); }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace wetbed::io
