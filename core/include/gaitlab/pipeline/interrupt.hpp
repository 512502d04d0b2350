// Stopping a run from outside: a signal (SIGINT, SIGTERM, SIGHUP) or Python's
// KeyboardInterrupt asks, the step loop looks at every step and ends the run as
// `interrupted`, its time series, events and summary written as for any other ending.
#pragma once

#include <stdexcept>

namespace gaitlab {

// A plugin's call ended by a stop request rather than by a failure (Python's KeyboardInterrupt
// raised in a Python plugin's code, which has asked request_stop first): the run ends
// `interrupted` at that step, not `plugin_failed`.
class PluginInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Asks the running step loop to stop at its next step. Async-signal-safe (lock-free atomics
// only): a signal handler may call it. Each call counts; `signal` is kept from the first.
void request_stop(int signal) noexcept;
// The signal of the first request since the last clear (0: none), and how many came.
int stop_signal() noexcept;
int stop_requests() noexcept;
void clear_stop_requests() noexcept;

// While it lives, SIGINT, SIGTERM and SIGHUP call request_stop; the third signal ends the
// process at once, as the signal's default would. The previous handlers come back when it
// goes. One at a time.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
};

}  // namespace gaitlab
