// A gait: which legs swing and how far through its swing or stance each leg is, at a time.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>

#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"

namespace gaitlab {

struct LegPhase {
  bool swing = false;   // in the air
  double cycle = 0;     // the leg's phase in its cycle, [0, 1); swing is [0, 1 - duty)
  double progress = 0;  // through the current swing or stance, [0, 1)
};

// Step geometry a gait asks for; the planner turns it into foot trajectories.
struct StepShape {
  double step_height = 0;    // m, swing foot clearance
  double stride_length = 0;  // m, foot travel per cycle relative to the body
};

// A reference that may be absent (C++20 has no std::optional<T&>).
template <class T>
using OptionalRef = std::optional<std::reference_wrapper<T>>;

class Gait {
 public:
  virtual ~Gait() = default;
  // Binds the gait to a robot's legs; throws std::invalid_argument if the gait cannot drive
  // it (e.g. a leg name its pattern does not know).
  virtual void prepare(const RobotModel& robot) = 0;
  virtual double cycle_time() const = 0;   // s
  virtual double duty_factor() const = 0;  // share of the cycle a leg is on the ground
  virtual StepShape step_shape() const = 0;
  // True if the gait claims the legs on the ground always keep the robot statically stable.
  virtual bool statically_stable() const = 0;
  // Phases of every leg at time t (s). `measured` is the sensed state, for adaptive gaits;
  // absent in a kinematics-only run. out.size() == robot.leg_count().
  virtual void phases(double t, OptionalRef<const RobotState> measured,
                      std::span<LegPhase> out) = 0;
};

}  // namespace gaitlab
