// A plugin that crashes the process (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) takes its run
// with it: nothing can be written safely then. What it leaves is the rows flushed so far
// (timeseries.partial.csv, read as an interrupted run) and one line on stderr naming the
// signal and the stage that was running, written by a handler that uses write(2) only.
#pragma once

namespace gaitlab {

// Installs the handler for those signals; it reports, then ends the process by the signal.
void install_crash_report();
// The stage running now ("gait.wave", "analysers[2] analyser.slip"), for the report; the text
// must outlive the run. Null: the core itself.
void set_running_stage(const char* name) noexcept;

}  // namespace gaitlab
