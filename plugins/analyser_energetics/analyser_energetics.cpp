// analyser.energetics: what the walk costs. Per joint and step the mechanical power tau q̇
// (tau the sensed joint torque, positive while the actuator drives the joint, negative while
// the joint drives it back: lowering a leg, braking a step) and, with the actuator model, the
// electrical power of a DC motor behind a gearbox:
//
//   motor torque  tau_m = tau / (G eta)  while the joint delivers power (tau q̇ >= 0, and
//                                         holding), the gear's friction against the motor;
//                 tau_m = tau eta / G    while it absorbs power (tau q̇ < 0), the friction
//                                         helping to hold;
//   current       i = tau_m / k_t
//   power         P = i^2 R + tau_m G q̇  (copper loss, plus the power at the back EMF)
//
// With eta = 1 that is tau^2 R / (k_t G)^2 + tau q̇. Negative electrical power (a joint
// generating) is lost (the usual assumption: a servo's driver dumps it) or recovered (counted
// against the rest, as a shared bus with a storage would).
//
// Energies integrate the powers over each step (the power sensed at the end of a step times
// its length: for a semi-implicit engine exactly the work tau Δq of the torque applied during
// the step). A leg's and the robot's energies are their joints' summed, each actuator paying
// its own; their power channels are the joints' summed at each step. The cost of transport is
// energy / (m g d), d the centre of gravity's horizontal path (analyser.trajectory's
// distance_travelled), over the run and up to arrival; energy per stride divides by the
// strides walked (the first leg's gait cycles, before arrival).
#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

// One joint's actuator, referred to the joint.
struct Actuator {
  double torque_constant = 0;  // N m/A, of the motor
  double resistance = 0;       // ohm, of the winding
  double gear_ratio = 1;       // motor turns per joint turn
  double efficiency = 1;       // of the gearbox, (0, 1]

  // The copper loss and the electrical power of the joint at torque tau and rate qd, W.
  std::pair<double, double> power(double tau, double qd) const {
    const bool absorbing = tau * qd < 0;
    const double motor_torque =
        absorbing ? tau * efficiency / gear_ratio : tau / (gear_ratio * efficiency);
    const double current = motor_torque / torque_constant;
    const double copper = current * current * resistance;
    return {copper, copper + motor_torque * gear_ratio * qd};
  }
};

// Each joint's actuator from the params: `groups` are shell patterns of joint names, one per
// group, each joint in the first group it matches; a list of values holds one per group or
// one for every group. Throws std::invalid_argument naming the parameter.
std::vector<Actuator> actuators(const gaitlab::Params& p, const gaitlab::RobotModel& robot) {
  std::vector<std::string> groups;
  std::istringstream words(p.text("groups"));
  for (std::string g; words >> g;) groups.push_back(g);
  if (groups.empty()) throw std::invalid_argument("groups: names no group");
  const auto values = [&](const char* name) {
    const std::vector<double>& v = p.reals(name);
    if (v.size() != 1 && v.size() != groups.size()) {
      throw std::invalid_argument(std::string(name) + ": " + std::to_string(v.size()) +
                                  " values for " + std::to_string(groups.size()) +
                                  " groups (give one per group, or one for all)");
    }
    return [&v](std::size_t g) { return v[v.size() == 1 ? 0 : g]; };
  };
  const auto k_t = values("torque_constant"), r = values("resistance");
  const auto ratio = values("gear_ratio"), eta = values("gear_efficiency");
  std::vector<bool> used(groups.size(), false);
  std::vector<Actuator> out;
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    const std::string& joint = robot.joint(j).name;
    std::size_t g = 0;
    while (g < groups.size() && fnmatch(groups[g].c_str(), joint.c_str(), 0) != 0) ++g;
    if (g == groups.size()) {
      throw std::invalid_argument("groups: joint '" + joint + "' of " + robot.name() +
                                  " is in no group");
    }
    used[g] = true;
    out.push_back({k_t(g), r(g), ratio(g), eta(g)});
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (!used[g]) {
      throw std::invalid_argument("groups: '" + groups[g] + "' takes no joint of " + robot.name());
    }
  }
  return out;
}

// Work and energy of one actuator, or of several summed, J.
struct Energy {
  double positive = 0;    // work while delivering power
  double negative = 0;    // work while absorbing power (<= 0)
  double electrical = 0;  // with the regeneration policy applied
  double copper = 0;      // the windings' loss, part of `electrical`
  double mechanical() const { return positive - negative; }  // |tau q̇| integrated
  void add(const Energy& e) {
    positive += e.positive;
    negative += e.negative;
    electrical += e.electrical;
    copper += e.copper;
  }
};

class Energetics : public gaitlab::Analyser {
 public:
  explicit Energetics(const gaitlab::Params& p)
      : params_(p),
        electrical_(p.boolean("electrical")),
        recover_(p.text("regeneration") == "recovered") {}

  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params& p,
                                                    const gaitlab::RobotModel& robot) {
    const bool electrical = p.boolean("electrical");
    if (electrical) actuators(p, robot);  // the groups' errors, before the run
    return channel_list(electrical, robot);
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    robot_ = &context.robot;
    if (electrical_) actuators_ = actuators(params_, *robot_);
    joints_.assign(robot_->joint_count(), {});
    channels_ = gaitlab::declare_channels(sink, channel_list(electrical_, *robot_));
    if (electrical_) warn_of_default_servo(sink);
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotState& s = step.state;
    const double dt = started_ ? s.time - last_time_ : 0.0;
    if (!started_) start_time_ = s.time;
    started_ = true;
    last_time_ = s.time;
    const Eigen::Vector2d cog = step.centre_of_mass.head<2>();
    if (dt > 0) distance_ += (cog - last_cog_).norm();
    last_cog_ = cog;

    const int per = electrical_ ? 2 : 1;  // channels per joint, leg and the total
    const std::size_t legs_at = robot_->joint_count() * per;
    double total = 0, total_electrical = 0;
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      const gaitlab::LegModel& model = robot_->leg(leg);
      double leg_power = 0, leg_electrical = 0;
      for (int i = 0; i < model.joint_count(); ++i) {
        const auto j = static_cast<std::size_t>(model.first_joint + i);
        const double tau = s.torque[model.first_joint + i];
        const double power = tau * s.qd[model.first_joint + i];
        Energy& e = joints_[j];
        (power >= 0 ? e.positive : e.negative) += power * dt;
        sink.set(channels_[j * per], power);
        leg_power += power;
        if (electrical_) {
          const auto [copper, drawn] = actuators_[j].power(tau, s.qd[model.first_joint + i]);
          const double electrical = recover_ ? drawn : std::max(drawn, 0.0);
          e.copper += copper * dt;
          e.electrical += electrical * dt;
          sink.set(channels_[j * per + 1], electrical);
          leg_electrical += electrical;
        }
      }
      sink.set(channels_[legs_at + leg * per], leg_power);
      if (electrical_) sink.set(channels_[legs_at + leg * per + 1], leg_electrical);
      total += leg_power;
      total_electrical += leg_electrical;
    }
    const std::size_t total_at = legs_at + robot_->leg_count() * per;
    sink.set(channels_[total_at], total);
    if (electrical_) sink.set(channels_[total_at + 1], total_electrical);

    // Strides: the first leg's cycle phase advances by less than half a cycle a step.
    if (!arrived_ && !step.phases.empty()) {
      const double cycle = step.phases.front().cycle;
      if (has_cycle_) strides_ += cycle - last_cycle_ + (cycle < last_cycle_ ? 1.0 : 0.0);
      has_cycle_ = true;
      last_cycle_ = cycle;
    }
    if (step.arrived && !arrived_) {
      arrived_ = true;
      at_arrival_ = robot_energy();
      arrival_time_ = s.time;
      arrival_distance_ = distance_;
    }
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    gaitlab::SummarySection out;
    if (!warning_.empty()) out["actuator_model_warning"] = warning_;
    const auto put = [&](const std::string& prefix, const Energy& e) {
      out[prefix + "positive_work"] = e.positive;
      out[prefix + "negative_work"] = e.negative;
      out[prefix + "mechanical_energy"] = e.mechanical();
      if (electrical_) {
        out[prefix + "electrical_energy"] = e.electrical;
        out[prefix + "copper_loss"] = e.copper;
      }
    };
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      const gaitlab::LegModel& model = robot_->leg(leg);
      Energy sum;
      for (int i = 0; i < model.joint_count(); ++i) {
        const auto j = static_cast<std::size_t>(model.first_joint + i);
        put("joints." + robot_->joint(j).name + ".", joints_[j]);
        sum.add(joints_[j]);
      }
      put("legs." + model.name + ".", sum);
    }
    const Energy all = robot_energy();
    put("", all);
    const double duration = last_time_ - start_time_;
    out["duration"] = duration;
    out["distance"] = distance_;
    out["mean_mechanical_power"] = duration > 0 ? all.mechanical() / duration : 0.0;
    if (electrical_) out["mean_electrical_power"] = duration > 0 ? all.electrical / duration : 0.0;
    out["regeneration"] = std::string(!electrical_ ? "none" : recover_ ? "recovered" : "lost");
    put_transport(out, "cost_of_transport.", all, distance_);
    out["arrived"] = arrived_;
    const Energy to_arrival = arrived_ ? at_arrival_ : Energy{};
    out["to_arrival.duration"] = arrived_ ? arrival_time_ - start_time_ : -1.0;
    out["to_arrival.distance"] = arrived_ ? arrival_distance_ : -1.0;
    out["to_arrival.mechanical_energy"] = arrived_ ? to_arrival.mechanical() : -1.0;
    if (electrical_) out["to_arrival.electrical_energy"] = arrived_ ? to_arrival.electrical : -1.0;
    put_transport(out, "to_arrival.cost_of_transport.", to_arrival,
                  arrived_ ? arrival_distance_ : 0.0);
    // Strides are counted up to arrival: energy per stride is of the walk.
    const Energy walked = arrived_ ? at_arrival_ : all;
    out["strides"] = strides_;
    out["energy_per_stride.mechanical"] = strides_ >= 1 ? walked.mechanical() / strides_ : -1.0;
    if (electrical_) {
      out["energy_per_stride.electrical"] = strides_ >= 1 ? walked.electrical / strides_ : -1.0;
    }
    return out;
  }

 private:
  // The default actuator is a hobby servo (6 N m stall, 6.6 rad/s no load): on a robot whose
  // joints the URDF gives far more (or far less) torque or speed, its electrical figures are
  // not that robot's. Said once, as an event at the start and in the summary, naming the
  // first such joint; the run goes on.
  void warn_of_default_servo(gaitlab::AnalysisSink& sink) {
    constexpr double kStall = 6.0, kNoLoadSpeed = 6.6;  // the MX-64's, N m and rad/s
    const bool defaults = params_.reals("torque_constant") == std::vector<double>{0.0091} &&
                          params_.reals("resistance") == std::vector<double>{2.93} &&
                          params_.reals("gear_ratio") == std::vector<double>{200};
    if (!defaults) return;
    for (std::size_t j = 0; j < robot_->joint_count(); ++j) {
      const gaitlab::JointModel& joint = robot_->joint(j);
      const bool torque = joint.max_torque > 2 * kStall || joint.max_torque < kStall / 4;
      const bool speed = std::isfinite(joint.max_speed) && joint.max_speed > 2 * kNoLoadSpeed;
      if (!torque && !speed) continue;
      char text[320];
      std::snprintf(text, sizeof text,
                    "the default actuator model (a 6 N m, 6.6 rad/s hobby servo) is outside joint "
                    "%s's %.3g N m, %.3g rad/s: the electrical figures are not this robot's; give "
                    "torque_constant, resistance and gear_ratio, or electrical: false",
                    joint.name.c_str(), joint.max_torque, joint.max_speed);
      warning_ = text;
      sink.raise({0.0, "warning", "analyser.energetics", warning_});
      return;
    }
  }

  // Power, and with the actuator model electrical power, per joint, per leg and in all.
  static std::vector<gaitlab::ChannelSpec> channel_list(bool electrical,
                                                        const gaitlab::RobotModel& robot) {
    std::vector<gaitlab::ChannelSpec> out;
    const auto add = [&](const std::string& prefix) {
      out.push_back({prefix + "power", "W"});
      if (electrical) out.push_back({prefix + "electrical_power", "W"});
    };
    for (std::size_t j = 0; j < robot.joint_count(); ++j) add(robot.joint(j).name + "_");
    for (const gaitlab::LegModel& leg : robot.legs()) add(leg.name + "_");
    add("total_");
    return out;
  }

  Energy robot_energy() const {
    Energy sum;
    for (const Energy& e : joints_) sum.add(e);
    return sum;
  }

  // Energy per weight and distance; -1 where the robot went less than a millimetre, where
  // the figure means nothing (and would be infinite standing still).
  void put_transport(gaitlab::SummarySection& out, const std::string& prefix, const Energy& e,
                     double distance) const {
    const double weight_distance = robot_->total_mass() * gaitlab::kStandardGravity * distance;
    const bool moved = distance >= 1e-3;
    out[prefix + "mechanical"] = moved ? e.mechanical() / weight_distance : -1.0;
    out[prefix + "positive_work"] = moved ? e.positive / weight_distance : -1.0;
    if (electrical_) out[prefix + "electrical"] = moved ? e.electrical / weight_distance : -1.0;
  }

  gaitlab::Params params_;
  bool electrical_, recover_;
  const gaitlab::RobotModel* robot_ = nullptr;
  std::vector<Actuator> actuators_;
  std::vector<int> channels_;
  std::vector<Energy> joints_;
  bool started_ = false, arrived_ = false, has_cycle_ = false;
  double start_time_ = 0, last_time_ = 0, distance_ = 0, strides_ = 0, last_cycle_ = 0;
  double arrival_time_ = 0, arrival_distance_ = 0;
  Eigen::Vector2d last_cog_{0, 0};
  Energy at_arrival_;
  std::string warning_;  // the default actuator model does not fit the robot
};

// The defaults are a hobby-robotics smart servo of the reference hexapod's class (4 N m peak,
// 6 rad/s), from the datasheet figures of a ROBOTIS Dynamixel MX-64 at 12 V: stall 6.0 N m at
// 4.1 A, no load 63 rpm, 200:1 gearing. R = V / I_stall; k_t = V / (G w_no_load), the no-load
// speed taken as the back EMF's alone; eta = tau_stall / (k_t G I_stall).
constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::bool_param("electrical", "true",
                        "also the electrical power through the actuator model below"),
    gaitlab::string_param("groups", "'*'",
                          "actuator groups: shell patterns of joint names, space-separated "
                          "(\"*_coxa *_femur *_tibia\"); a joint takes the first it matches"),
    gaitlab::real_list_param("torque_constant", "[0.0091]", 1e-6, 100, "N m/A",
                             "the motor's k_t, one per group or one for all; default: a "
                             "Dynamixel MX-64 at 12 V (datasheet: stall 6.0 N m at 4.1 A, no "
                             "load 63 rpm, 200:1), V / (G w_no_load)"),
    gaitlab::real_list_param("resistance", "[2.93]", 0, 1e3, "ohm",
                             "the winding's resistance, per group or for all; default: the "
                             "MX-64's V / I_stall = 12 V / 4.1 A"),
    gaitlab::real_list_param("gear_ratio", "[200]", 1e-3, 1e5, "",
                             "motor turns per joint turn, per group or for all; default: the "
                             "MX-64's 200:1"),
    gaitlab::real_list_param("gear_efficiency", "[0.8]", 0.01, 1, "",
                             "the gearbox's efficiency, per group or for all; default: the "
                             "MX-64's tau_stall / (k_t G I_stall) = 6.0 / (0.0091 * 200 * 4.1)"),
    gaitlab::choice_param("regeneration", "lost", "lost|recovered",
                          "a joint's negative electrical power: lost (a servo driver dumps "
                          "it), or recovered (counted against the others')"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, Energetics, "analyser.energetics", "1.0.0",
               "joint power, work and energy, mechanical and electrical; cost of transport",
               kParams)
