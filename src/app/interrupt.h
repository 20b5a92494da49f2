#pragma once
// Graceful interruption of long commands: while an InterruptScope lives, the first SIGINT or
// SIGTERM only records the signal (the command polls interrupt_signal() between frames, finishes
// the frames in flight and exits with 128 + signal); a second one terminates at once (default
// action), for a run that does not stop soon enough.
namespace crowdsynth {

class InterruptScope {
 public:
  InterruptScope();   // installs the handlers and clears any earlier signal
  ~InterruptScope();  // restores the previous handlers
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

// The signal received (SIGINT, SIGTERM) since the scope began, or 0.
int interrupt_signal();

// The conventional exit code of a run stopped by `signal`: 128 + signal (130 SIGINT, 143 SIGTERM).
inline int interrupted_exit_code(int signal) {
  return 128 + signal;
}

// "SIGINT", "SIGTERM" or "a signal".
const char* signal_name(int signal);

}  // namespace crowdsynth
