#pragma once
// SIGINT / SIGTERM: a run stops between two steps within about a second of wall time,
// writes a checkpoint there, its last snapshot, its analyses and its summary (status
// "interrupted"), and the command exits 128 + signal.
namespace wetbed::io {

// Installs the handlers (idempotent). The handler only sets a flag; a second signal of
// the same kind takes its default action (terminates).
void install_interrupt_handlers();
// The signal received since the handlers were installed, 0 if none.
int interrupt_signal();
// The name of a signal ("SIGINT", "SIGTERM"; "signal N" otherwise).
const char* signal_name(int sig);

}  // namespace wetbed::io
