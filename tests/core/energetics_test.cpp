// analyser.energetics on cases with a known answer: a joint driven at a constant torque and
// rate does tau q̇ t of work (and the actuator model's electrical energy, regenerated power lost
// or recovered); a robot held still does no work and pays its holding torques' copper loss (by
// hand, and standing in ODE); a leg lowered by its braking joints from a raised posture gives
// back the energy it loses as negative work (a fixed-base leg in ODE, against the energy of
// the core's model); and actuator groups that do not fit the robot are errors in the config.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;
using test::summary_number;

const std::shared_ptr<const PluginModule>& module() {
  static const auto m =
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-analyser-energetics.so");
  return m;
}

// The defaults' actuator, by hand (the schema's numbers).
constexpr double kKt = 0.0091, kR = 2.93, kG = 200;

// `steps` states at 1 kHz of the robot standing, body moving along x at `speed`.
std::vector<RobotState> standing(int steps, double speed = 0) {
  std::vector<RobotState> states;
  for (int i = 0; i < steps; ++i) {
    RobotState s = kit::standing_state(kit::reference_hexapod(), i * 1e-3);
    s.body.position.x() = speed * s.time;
    states.push_back(s);
  }
  return states;
}

TEST(EnergeticsAnalyser, AJointAtConstantTorqueAndRateDoesTauQdTimesT) {
  const RobotModel& robot = kit::reference_hexapod();
  const double tau = 0.5, rate = 2.0, speed = 0.1;
  auto states = standing(2001, speed);  // 2 s
  for (auto& s : states) {
    s.torque[0] = tau;
    s.qd[0] = rate;
  }
  // The gait's first leg through 4 cycles of 0.5 s; arrived from 1.5 s.
  std::vector<std::vector<LegPhase>> phases(states.size(),
                                            std::vector<LegPhase>(robot.leg_count()));
  for (std::size_t k = 0; k < states.size(); ++k) {
    phases[k][0].cycle = std::fmod(states[k].time / 0.5, 1.0);
  }
  auto a = kit::create<Analyser>(module(), "{gear_efficiency: [1]}");
  const auto out =
      kit::run_analyser(*a, robot, states, {{0, 0}, {2, 0}}, kit::flat_ground(), phases, 1500);
  const double t = 2.0;
  EXPECT_NEAR(summary_number(out.summary, "joints.L1_coxa.positive_work"), tau * rate * t, 1e-12);
  EXPECT_EQ(summary_number(out.summary, "joints.L1_coxa.negative_work"), 0.0);
  EXPECT_EQ(summary_number(out.summary, "joints.L1_femur.mechanical_energy"), 0.0);
  EXPECT_NEAR(summary_number(out.summary, "legs.L1.mechanical_energy"), tau * rate * t, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "mechanical_energy"), tau * rate * t, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "mean_mechanical_power"), tau * rate, 1e-12);
  // Electrical: the copper loss (tau / (k_t G))^2 R plus tau q̇ (eta = 1).
  const double copper = std::pow(tau / (kKt * kG), 2) * kR;
  EXPECT_NEAR(summary_number(out.summary, "copper_loss"), copper * t, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "electrical_energy"), (copper + tau * rate) * t, 1e-12);
  // Cost of transport: energy / (m g d), the body carrying the centre of mass 0.2 m.
  const double weight = robot.total_mass() * kStandardGravity;
  EXPECT_NEAR(summary_number(out.summary, "distance"), speed * t, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "cost_of_transport.mechanical"),
              tau * rate * t / (weight * speed * t), 1e-9);
  EXPECT_NEAR(summary_number(out.summary, "cost_of_transport.electrical"),
              (copper + tau * rate) / (weight * speed), 1e-9);
  // Up to arrival at 1.5 s: three strides walked, each a third of the energy to then.
  EXPECT_NEAR(summary_number(out.summary, "to_arrival.mechanical_energy"), tau * rate * 1.5, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "to_arrival.cost_of_transport.mechanical"),
              tau * rate / (weight * speed), 1e-9);
  EXPECT_NEAR(summary_number(out.summary, "strides"), 3.0, 1e-9);
  EXPECT_NEAR(summary_number(out.summary, "energy_per_stride.mechanical"), tau * rate * 0.5, 1e-9);
  // The channels: each joint's power, its leg's and the robot's.
  ASSERT_EQ(out.channels[0], "L1_coxa_power[W]");
  ASSERT_EQ(out.channels[1], "L1_coxa_electrical_power[W]");
  EXPECT_EQ(out.rows.back()[0], tau * rate);
  EXPECT_EQ(out.channels.size(), 2 * (robot.joint_count() + robot.leg_count() + 1));
  EXPECT_EQ(out.channels[out.channels.size() - 2], "total_power[W]");
  EXPECT_NEAR(out.rows.back()[out.channels.size() - 2], tau * rate, 1e-15);
}

// A joint driven backwards (tau q̇ < 0) through a gearbox of efficiency eta: the motor torque
// is tau eta / G, the electrical power i^2 R + eta tau q̇, negative here: lost by default,
// recovered on request.
TEST(EnergeticsAnalyser, RegeneratedPowerIsLostOrRecovered) {
  const RobotModel& robot = kit::reference_hexapod();
  const double tau = 0.5, rate = -2.0, eta = 0.8;
  auto states = standing(1001);
  for (auto& s : states) {
    s.torque[4] = tau;  // L2_femur
    s.qd[4] = rate;
  }
  const double copper = std::pow(tau * eta / (kKt * kG), 2) * kR;
  const double drawn = copper + eta * tau * rate;
  ASSERT_LT(drawn, 0.0) << "the case must generate";
  for (const char* regeneration : {"lost", "recovered"}) {
    auto a = kit::create<Analyser>(module(), std::string("{regeneration: ") + regeneration + "}");
    const auto out = kit::run_analyser(*a, robot, states);
    EXPECT_NEAR(summary_number(out.summary, "legs.L2.negative_work"), tau * rate, 1e-12);
    EXPECT_EQ(summary_number(out.summary, "legs.L2.positive_work"), 0.0);
    EXPECT_NEAR(summary_number(out.summary, "joints.L2_femur.copper_loss"), copper, 1e-12);
    EXPECT_NEAR(summary_number(out.summary, "joints.L2_femur.electrical_energy"),
                std::string(regeneration) == "lost" ? 0.0 : drawn, 1e-12)
        << regeneration;
    // Standing still: no distance, so no cost of transport (-1, never infinite).
    EXPECT_EQ(summary_number(out.summary, "cost_of_transport.mechanical"), -1.0);
    EXPECT_EQ(summary_number(out.summary, "energy_per_stride.mechanical"), -1.0);
  }
}

// Held exactly still with the static torques: no work, and each joint's copper loss
// (tau / (k_t G eta))^2 R for the whole time (a held load counts as driven).
TEST(EnergeticsAnalyser, ARobotHeldStillDoesNoWorkAndPaysItsHoldingTorquesCopperLoss) {
  const RobotModel& robot = kit::reference_hexapod();
  auto states = standing(1001);
  Eigen::VectorXd tau(static_cast<Eigen::Index>(robot.joint_count()));
  for (Eigen::Index j = 0; j < tau.size(); ++j) tau[j] = 0.1 * static_cast<double>(j % 7) - 0.3;
  for (auto& s : states) s.torque = tau;
  auto a = kit::create<Analyser>(module(), "{}");
  const auto out = kit::run_analyser(*a, robot, states);
  const double eta = 0.8, t = 1.0;
  EXPECT_EQ(summary_number(out.summary, "mechanical_energy"), 0.0);
  const double expected = tau.squaredNorm() * kR / std::pow(kKt * kG * eta, 2) * t;
  EXPECT_NEAR(summary_number(out.summary, "copper_loss"), expected, 1e-12);
  EXPECT_NEAR(summary_number(out.summary, "electrical_energy"), expected, 1e-12);
}

// The same standing in ODE on its servos (eta = 1 here). The energies of the first second
// (the body settling onto its feet) are taken away: the run of 1 s is the first second of the
// run of 3 s, bit for bit. Over the 2 s left the joints barely move: the work is under 1 % of
// the holding torques' copper loss (0.19 % seen), which equals the sensed torques' by hand.
TEST(EnergeticsAnalyser, StandingInOdeCostsTheCopperLossOfItsHoldingTorques) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const RobotModel& robot = kit::reference_hexapod();
  const auto run = [](double duration, const fs::path& out) {
    const PipelineConfig c = load_pipeline_config(
        test::source_path("configs/examples/stand_ode.yaml"),
        {parse_override("analysers=[{type: analyser.energetics, params: {gear_efficiency: [1]}}]"),
         parse_override("task.duration=" + std::to_string(duration)),
         parse_override("output.record_rate=1000")},
        default_plugin_folders());
    EXPECT_TRUE(run_pipeline(c, {out.string(), {}}).completed);
    return test::read_summary(out)["analyser.energetics"];
  };
  const fs::path first = test::fresh_temp_folder("energetics_1s");
  const fs::path whole = test::fresh_temp_folder("energetics_3s");
  const auto s1 = run(1, first), s3 = run(3, whole);
  const auto held = [&](const char* key) { return s3[key].get<double>() - s1[key].get<double>(); };
  // By hand from the recorded sensed torques after 1 s, every step recorded.
  const auto rows = test::csv_rows(test::read_file(whole / "timeseries.csv"));
  ASSERT_EQ(rows.size(), 3001u);
  double copper = 0;
  for (std::size_t k = 1001; k < rows.size(); ++k) {
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const double torque = rows[k].at(robot.joint(j).name + "_torque[N m]");
      copper += std::pow(torque / (kKt * kG), 2) * kR * 1e-3;
    }
  }
  EXPECT_NEAR(held("copper_loss"), copper, 1e-9 * copper);
  EXPECT_GT(copper, 0.1) << "J: the femurs and tibias hold the body's weight";
  EXPECT_LT(held("mechanical_energy"), 0.01 * copper);
  EXPECT_NEAR(held("electrical_energy"), copper, 0.01 * copper);
  fs::remove_all(first);
  fs::remove_all(whole);
}

// A fixed-base hexapod in ODE, each leg released from a raised posture and lowered by its
// joints acting as brakes (tau = -c q̇ of the last step's rate): the actuators absorb (positive
// work only where a joint's rate turns within a step: 5e-9 J seen), and what they absorb is
// the energy the leg loses, E(0) - E(T), less what the joints' own viscous damping (not part
// of the sensed torque) dissipates. The balance holds to the engine's first-order step: 0.05 %
// of the energy lost seen at 1 ms, held to 0.5 %.
TEST(EnergeticsAnalyser, ALegLoweredByItsBrakingJointsReturnsItsEnergyAsNegativeWork) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const RobotModel& robot = kit::reference_hexapod();
  auto physics = kit::create<PhysicsBackend>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-physics-ode.so"), "{}");
  WorldSetup setup;
  setup.fixed_base = true;
  setup.initial_body.position = {0, 0, 1.0};
  setup.initial_q = robot.standing_q();
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg)
    setup.initial_q.segment<3>(robot.leg(leg).first_joint) = Eigen::Vector3d(0.3, 0.2, -0.6);
  physics->build(robot, Heightfield::flat(4, 0.5, 0, 0.8), setup);
  const double dt = physics->timestep(), brake = 0.05;  // N m s/rad
  const int steps = static_cast<int>(std::lround(0.5 / dt));
  std::vector<RobotState> states;
  RobotState state(robot);
  physics->read(state);
  states.push_back(state);
  JointCommand command;
  command.mode = JointCommand::Mode::Torque;
  for (int k = 1; k <= steps; ++k) {
    command.torque = -brake * state.qd;
    physics->apply(command);
    physics->step();
    physics->read(state);
    state.time = k * dt;
    states.push_back(state);
  }
  auto a = kit::create<Analyser>(module(), "{electrical: false}");
  const auto out = kit::run_analyser(*a, robot, states);

  const Eigen::Vector3d gravity(0, 0, -kStandardGravity);
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    const LegModel& model = robot.leg(leg);
    // The leg's energy in the core's model: kinetic 1/2 q̇ᵀ M q̇, potential of its links.
    const auto energy = [&](const RobotState& s) {
      const LegVector q = s.leg_q(leg), qd = s.leg_qd(leg);
      const LegFrames frames = leg_frames(model, q);
      double potential = 0;
      for (int i = 0; i < model.joint_count(); ++i) {
        const Eigen::Vector3d com = s.body.position + leg_to_body(model, frames.link_com[i]);
        potential -= model.joints[static_cast<std::size_t>(i)].link.mass * gravity.dot(com);
      }
      return 0.5 * qd.dot(mass_matrix(model, q) * qd) + potential;
    };
    double damped = 0;
    for (std::size_t k = 1; k < states.size(); ++k) {
      const LegVector qd = states[k].leg_qd(leg);
      for (int i = 0; i < model.joint_count(); ++i)
        damped += model.joints[static_cast<std::size_t>(i)].damping * qd[i] * qd[i] * dt;
      for (int i = 0; i < model.joint_count(); ++i) {
        const JointModel& joint = model.joints[static_cast<std::size_t>(i)];
        ASSERT_GT(states[k].leg_q(leg)[i], joint.lower + 0.05) << "clear of the limit";
        ASSERT_LT(states[k].leg_q(leg)[i], joint.upper - 0.05) << "clear of the limit";
      }
    }
    const double lost = energy(states.front()) - energy(states.back());
    const double absorbed = -summary_number(out.summary, "legs." + model.name + ".negative_work");
    EXPECT_LT(summary_number(out.summary, "legs." + model.name + ".positive_work"), 1e-6 * lost);
    EXPECT_GT(absorbed, 0.5 * lost) << "the brakes take most of it";
    EXPECT_NEAR(absorbed, lost - damped, 0.005 * lost) << model.name;
  }
}

// Groups that do not fit the robot are config errors at the analyser's place.
TEST(EnergeticsAnalyser, ActuatorGroupsThatDoNotFitTheRobotAreConfigErrors) {
  const auto message = [](const std::string& params) {
    try {
      load_pipeline_config(
          test::source_path("configs/examples/walk_kinematic.yaml"),
          {parse_override("analysers=[{type: analyser.energetics, params: " + params + "}]")},
          default_plugin_folders());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{groups: '*_coxa *_femur'}")
                .find("joint 'L1_tibia' of reference_hexapod "
                      "is in no group"),
            std::string::npos)
      << message("{groups: '*_coxa *_femur'}");
  EXPECT_NE(message("{groups: '* *_knee'}").find("'*_knee' takes no joint"), std::string::npos);
  EXPECT_NE(message("{groups: '*_coxa *_femur *_tibia', gear_ratio: [100, 200]}")
                .find("gear_ratio: 2 values for 3 groups"),
            std::string::npos);
  EXPECT_NE(message("{gear_efficiency: [1.5]}").find("gear_efficiency[0]"), std::string::npos);
  EXPECT_EQ(message("{groups: '*_coxa *_femur *_tibia', gear_ratio: [100, 200, 300]}"), "no error");
}

// The default actuator (a 6 N m hobby servo) fits the reference hexapod's 4 N m joints; on the
// sample quadruped's 25-35 N m joints it does not, and the analyser says so, once, as an
// event at the start and in its summary, naming the joint.
TEST(Energetics, WarnsWhenTheDefaultActuatorDoesNotFitTheRobot) {
  auto fits = kit::create<Analyser>(module());
  const kit::AnalyserOutput hexapod =
      kit::run_analyser(*fits, kit::reference_hexapod(), standing(3));
  EXPECT_EQ(hexapod.summary.count("actuator_model_warning"), 0u);
  EXPECT_TRUE(hexapod.events.empty());

  const RobotModel& quadruped = kit::sample_quadruped();
  std::vector<RobotState> states(3, kit::standing_state(quadruped));
  auto misfit = kit::create<Analyser>(module());
  const kit::AnalyserOutput out = kit::run_analyser(*misfit, quadruped, states);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].type, "warning");
  const auto& warning = std::get<std::string>(out.summary.at("actuator_model_warning"));
  EXPECT_NE(warning.find("outside joint FL_hip_joint's 25 N m"), std::string::npos) << warning;
  // Given the robot's own actuators, nothing to say.
  auto own = kit::create<Analyser>(module(), "{torque_constant: [0.05], gear_ratio: [100]}");
  EXPECT_EQ(kit::run_analyser(*own, quadruped, states).summary.count("actuator_model_warning"), 0u);
}

}  // namespace
}  // namespace gaitlab
