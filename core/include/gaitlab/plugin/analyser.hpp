// Observes each step of a run: records named channels with units, raises events and
// contributes a section of summary.json.
#pragma once

#include <map>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/summary.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct Event {
  double time = 0;      // s
  std::string type;     // e.g. "slip", "unreachable"
  std::string subject;  // e.g. a leg name
  std::string detail;
};

// What an analyser writes into; the core owns the storage.
class AnalysisSink {
 public:
  virtual ~AnalysisSink() = default;
  // Declares a channel before the first step; returns its id.
  virtual int declare_channel(const std::string& name, const std::string& unit) = 0;
  virtual void set(int channel, double value) = 0;  // this step's value
  virtual void raise(Event event) = 0;
};

// Everything an analyser sees at one step.
struct StepView {
  const RobotState& state;
  const JointTargets& desired;
  const JointCommand& command;
  std::size_t step = 0;
  std::span<const LegPhase> phases;  // per leg, as planned; empty: every leg in stance
};

// What an analyser knows of the run before its first step.
struct AnalysisContext {
  const RobotModel& robot;
  std::vector<Eigen::Vector2d> waypoints;  // m, world: the task's path
  const Heightfield* terrain = nullptr;    // the ground, when there is one
};

class Analyser {
 public:
  virtual ~Analyser() = default;
  virtual void prepare(const AnalysisContext& context, AnalysisSink& sink) = 0;
  virtual void observe(const StepView& step, AnalysisSink& sink) = 0;
  // After the last step: raises what is still open (a slip running at the end) and
  // returns the analyser's section of summary.json.
  virtual SummarySection finish(AnalysisSink& sink) = 0;
};

}  // namespace gaitlab
