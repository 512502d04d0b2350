#include "gaitlab/pipeline/crash_report.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace gaitlab {
namespace {

std::atomic<const char*> running_stage{nullptr};
static_assert(std::atomic<const char*>::is_always_lock_free, "read by a signal handler");

void say(const char* text) {
  const std::size_t length = std::strlen(text);
  for (std::size_t done = 0; done < length;) {
    const ssize_t n = ::write(STDERR_FILENO, text + done, length - done);
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

const char* name_of(int signal) {
  switch (signal) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    default: return "a signal";
  }
}

void on_crash(int signal) {
  const char* stage = running_stage.load();
  say("gaitlab: the process crashed (");
  say(name_of(signal));
  say(") while running ");
  say(stage != nullptr ? stage : "the core");
  say("; the rows recorded until then are in the run folder's timeseries.partial.csv\n");
  // SA_RESETHAND put the default action back: the process ends by the signal, as it would have.
  ::raise(signal);
}

}  // namespace

void install_crash_report() {
  struct sigaction action {};
  action.sa_handler = on_crash;
  action.sa_flags = SA_RESETHAND | SA_NODEFER;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    sigaction(signal, &action, nullptr);
  }
}

void set_running_stage(const char* name) noexcept {
  running_stage.store(name);
}

}  // namespace gaitlab
