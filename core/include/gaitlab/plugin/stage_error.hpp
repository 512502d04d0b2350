// A plugin's failure on its way from where it arose to the run's summary, as one type: the
// config slot of the plugin that failed ("gait", "controller", "physics", "analysers[1]"; or
// "planner", the core's own walking planner) and what went wrong. The run loop's wrapper of
// each plugin call throws it for what the plugin threw; the walking planner throws it for the
// gait it calls (the gait's exception, or phases that break the gait's contract).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace gaitlab {

class StageError : public std::runtime_error {
 public:
  StageError(std::string slot, const std::string& message)
      : std::runtime_error(message), slot_(std::move(slot)) {}
  const std::string& slot() const { return slot_; }

 private:
  std::string slot_;
};

}  // namespace gaitlab
