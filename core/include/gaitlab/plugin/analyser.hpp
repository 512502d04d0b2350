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
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// A number an event carries (a slip's duration, its peak ratio): a typed column of
// events.csv, headed NAME[UNIT], empty in the rows of events without it.
struct EventValue {
  std::string name;  // "duration", "peak_ratio"
  std::string unit;  // "s", "m"; "" for a pure number
  double value = 0;
};

struct Event {
  double time = 0;                      // s
  std::string type;                     // e.g. "slip", "unreachable"
  std::string subject;                  // e.g. a leg name
  std::string detail;                   // the event in words, for people
  std::vector<EventValue> values = {};  // its numbers, for programs (may be left out)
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
  // The run's own arrival (the planner's: the last waypoint reached after the others, in
  // order, within planner.arrival_tolerance), so every section of summary.json agrees on it.
  bool arrived = false;
  // The measured posture's kinematics, computed once per step for every analyser (as
  // Pinocchio's Data holds a model's intermediate results): each leg's frames at the state's
  // joint angles (robot_leg_frames, leg frames), and the whole robot's centre of mass in the
  // world, m. The core and the plugin test kit always fill both.
  std::span<const LegFrames> frames;
  Eigen::Vector3d centre_of_mass{0, 0, 0};
};

// What an analyser knows of the run before its first step. It lives until after finish().
struct AnalysisContext {
  const RobotModel& robot;
  std::vector<Eigen::Vector2d> waypoints;  // m, world: the task's path
  const Heightfield& terrain;              // the ground (flat when the config has none)
};

// An analyser class declares its channels up front, so `gaitlab validate` can check a
// filter's channel names without creating the analyser:
//   static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
//                                                     const gaitlab::RobotModel&);
// prepare() then declares exactly these, in this order (the core refuses any other).
class Analyser;

// Declares `specs` in order; returns their ids (the usual first line of prepare()).
inline std::vector<int> declare_channels(AnalysisSink& sink,
                                         const std::vector<ChannelSpec>& specs) {
  std::vector<int> ids;
  ids.reserve(specs.size());
  for (const ChannelSpec& c : specs) ids.push_back(sink.declare_channel(c.name, c.unit));
  return ids;
}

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
