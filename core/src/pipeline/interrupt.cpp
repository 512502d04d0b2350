#include "gaitlab/pipeline/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace gaitlab {
namespace {

std::atomic<int> first_signal{0};
std::atomic<int> requests{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch these");

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction previous[std::size(kSignals)];

void on_signal(int signal) {
  request_stop(signal);
  if (stop_requests() >= 3) {
    // Asked thrice: the default action (termination by this signal), now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

void request_stop(int signal) noexcept {
  int none = 0;
  first_signal.compare_exchange_strong(none, signal);
  requests.fetch_add(1);
}

int stop_signal() noexcept {
  return first_signal.load();
}
int stop_requests() noexcept {
  return requests.load();
}

void clear_stop_requests() noexcept {
  first_signal.store(0);
  requests.store(0);
}

StopOnSignals::StopOnSignals() {
  clear_stop_requests();
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < std::size(kSignals); ++i)
    sigaction(kSignals[i], &action, &previous[i]);
}

StopOnSignals::~StopOnSignals() {
  for (std::size_t i = 0; i < std::size(kSignals); ++i)
    sigaction(kSignals[i], &previous[i], nullptr);
}

}  // namespace gaitlab
