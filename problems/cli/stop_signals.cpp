#include "problems/cli/stop_signals.hpp"

#include <csignal>

namespace delassus {

namespace {

// The handler only sets it (async-signal-safe); the recorder looks after each step.
volatile std::sig_atomic_t stop_signal = 0;

extern "C" void remember_stop_signal(int signal) {
  stop_signal = signal;
}

}  // namespace

StopSignals::StopSignals() {
  stop_signal = 0;
  struct sigaction action = {};
  action.sa_handler = remember_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &action, &previous_interrupt_);
  sigaction(SIGTERM, &action, &previous_terminate_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_interrupt_, nullptr);
  sigaction(SIGTERM, &previous_terminate_, nullptr);
}

int StopSignals::pending() {
  return stop_signal;
}

}  // namespace delassus
