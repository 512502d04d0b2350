// gaitlab-conformance MODULE: one suite of physics tests, run against any physics backend
// module by its path (as gz-physics runs its common tests against every engine plugin).
// Each tolerance says where it comes from. A test a backend cannot run (a capability it
// lacks) is skipped with the reason; no tolerance depends on the backend.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <set>

#include "gaitlab/pipeline/divergence.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"

namespace {

namespace kit = gaitlab::testing;
using Eigen::Vector3d;
using gaitlab::JointCommand;
using gaitlab::RobotModel;
using gaitlab::RobotState;

std::string g_module_path;
// The backend's params for every test (--params), YAML; a test's own keys override them.
std::string g_params = "{}";

// g_params with `key` set to `value`.
std::string params_with(const std::string& key, double value) {
  YAML::Node params = YAML::Load(g_params);
  params[key] = value;
  YAML::Emitter out;
  out << YAML::Flow << params;
  return out.c_str();
}
constexpr double kG = gaitlab::kStandardGravity;

// A fresh world: one backend object, built once.
struct World {
  World(const RobotModel& r, gaitlab::Heightfield t, const gaitlab::WorldSetup& setup,
        const std::string& params = g_params)
      : robot(r), terrain(std::move(t)), state(r) {
    backend = kit::create<gaitlab::PhysicsBackend>(kit::load_module(g_module_path), params);
    backend->build(robot, terrain, setup);
    backend->read(state);
  }
  // Steps for `seconds`, asking `control` for a command before every step.
  void run(double seconds, const std::function<void(const RobotState&, JointCommand&)>& control,
           const std::function<void(const RobotState&)>& observe = {}) {
    const auto steps = static_cast<int>(std::lround(seconds / backend->timestep()));
    for (int k = 0; k < steps; ++k) {
      control(state, command);
      backend->apply(command);
      backend->step();
      backend->read(state);
      if (observe) observe(state);
    }
  }
  const RobotModel& robot;
  gaitlab::Heightfield terrain;
  gaitlab::PluginPtr<gaitlab::PhysicsBackend> backend;
  RobotState state;
  JointCommand command;
};

bool has(std::uint32_t capability) {
  return (kit::load_module(g_module_path)->descriptor().capabilities & capability) != 0;
}

JointCommand zero_torque(const RobotModel& robot) {
  JointCommand c;
  c.mode = JointCommand::Mode::Torque;
  c.torque = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.joint_count()));
  return c;
}

// Holds the nominal stance in torque mode: the static model's torque for each foot carrying
// its share of the weight against `gravity` (G(q) - J^T F, F = -m g / 6), plus a PD on the
// posture. With the feet's load fed forward the legs do not sag, so no internal friction
// builds up between the feet.
std::function<void(const RobotState&, JointCommand&)> stance_controller(const RobotModel& robot,
                                                                        const Vector3d& gravity) {
  return [&robot, gravity](const RobotState& s, JointCommand& c) {
    c.mode = JointCommand::Mode::Torque;
    c.torque.resize(static_cast<Eigen::Index>(robot.joint_count()));
    const Eigen::Matrix3d body = s.body.orientation.toRotationMatrix();
    const Vector3d foot_force_world = -robot.total_mass() * gravity / robot.leg_count();
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const gaitlab::LegModel& lm = robot.leg(leg);
      const gaitlab::LegVector q = s.leg_q(leg), qd = s.leg_qd(leg);
      const Vector3d g_leg = gaitlab::gravity_in_leg_frame(lm, body, gravity);
      const Vector3d f_leg = (body * gaitlab::leg_rotation(lm)).transpose() * foot_force_world;
      const gaitlab::LegVector feed_forward =
          gaitlab::gravity_torque(lm, q, g_leg) - gaitlab::leg_jacobian(lm, q).transpose() * f_leg;
      const gaitlab::LegVector pd = 40.0 * (lm.stance - q) - 0.2 * qd;
      c.torque.segment(lm.first_joint, lm.joint_count()) = feed_forward + pd;
    }
  };
}

gaitlab::WorldSetup standing_setup(const RobotModel& robot, double ground = 0.0) {
  gaitlab::WorldSetup setup;
  setup.initial_body.position = {0, 0, ground + gaitlab::stance_body_height(robot)};
  return setup;
}

// 1. Free fall: z(t) = z0 - g t^2 / 2 before any contact.
TEST(Conformance, FreeFallFollowsGravity) {
  const RobotModel& robot = kit::reference_hexapod();
  gaitlab::WorldSetup setup;
  setup.initial_body.position = {0, 0, 2.0};
  World w(robot, gaitlab::Heightfield::flat(4, 0.5, 0, 0.8), setup);
  const double dt = w.backend->timestep();
  double worst = 0, t = 0;
  w.run(
      0.4, [&](const RobotState&, JointCommand& c) { c = zero_torque(robot); },
      [&](const RobotState& s) {
        t += dt;
        worst = std::max(worst, std::abs(s.body.position.z() - (2.0 - 0.5 * kG * t * t)));
      });
  // A first-order integrator (explicit or semi-implicit Euler, as both engines use) is off by
  // g dt t / 2 after t seconds; allow twice that.
  EXPECT_LT(worst, kG * dt * 0.4) << "worst error in z, m";
  EXPECT_NEAR(w.state.body.linear_velocity.z(), -kG * 0.4, kG * dt) << "vz after 0.4 s";
}

// 2. One fixed-base leg swinging under gravity, unactuated, against the core's M, H, G
//    (with the robot file's joint damping), integrated with RK4 at a far smaller step.
TEST(Conformance, UnactuatedLegSwingsLikeTheCoreModel) {
  if (!has(gaitlab::kCapFixedBase)) GTEST_SKIP() << "the backend has no fixed_base capability";
  const RobotModel& robot = kit::reference_hexapod();
  const gaitlab::LegModel& leg = robot.leg(0);
  const Vector3d q0(0.3, 0.2, -0.6);
  gaitlab::WorldSetup setup;
  setup.fixed_base = true;
  setup.initial_body.position = {0, 0, 1.0};
  setup.initial_q = robot.standing_q();
  setup.initial_q.head<3>() = q0;
  const double duration = 0.3;
  // Reference: RK4 at 10 us (its own error is far below a micro-radian here).
  const Vector3d g_leg(0, 0, -kG);
  const Vector3d damping(leg.joints[0].damping, leg.joints[1].damping, leg.joints[2].damping);
  auto accel = [&](const Vector3d& q, const Vector3d& qd) -> Vector3d {
    const Eigen::Matrix3d m = gaitlab::mass_matrix(leg, q);
    const Vector3d h = gaitlab::coriolis_torque(leg, q, qd);
    const Vector3d g = gaitlab::gravity_torque(leg, q, g_leg);
    return m.lu().solve(-h - g - damping.cwiseProduct(qd));
  };
  std::vector<Vector3d> reference;
  {
    Vector3d q = q0, qd = Vector3d::Zero();
    const double h = 1e-5;
    for (int k = 0; k <= static_cast<int>(std::lround(duration / h)); ++k) {
      reference.push_back(q);
      const Vector3d k1q = qd, k1v = accel(q, qd);
      const Vector3d k2q = qd + 0.5 * h * k1v, k2v = accel(q + 0.5 * h * k1q, qd + 0.5 * h * k1v);
      const Vector3d k3q = qd + 0.5 * h * k2v, k3v = accel(q + 0.5 * h * k2q, qd + 0.5 * h * k2v);
      const Vector3d k4q = qd + h * k3v, k4v = accel(q + h * k3q, qd + h * k3v);
      q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  // The worst joint error of the engine's swing against the reference, at the engine's own
  // timestep or at `timestep` when given.
  const auto swing_error = [&](double timestep) {
    World w(robot, gaitlab::Heightfield::flat(4, 0.5, 0, 0.8), setup,
            timestep > 0 ? params_with("timestep", timestep) : g_params);
    const double dt = w.backend->timestep();
    double worst = 0, t = 0;
    w.run(
        duration, [&](const RobotState&, JointCommand& c) { c = zero_torque(robot); },
        [&](const RobotState& s) {
          t += dt;
          const Vector3d expected = reference[static_cast<std::size_t>(std::lround(t / 1e-5))];
          worst = std::max(worst, (Vector3d(s.leg_q(0)) - expected).cwiseAbs().maxCoeff());
        });
    EXPECT_GT((Vector3d(w.state.leg_q(0)) - q0).norm(), 0.3) << "the leg did swing";
    return std::pair{worst, dt};
  };
  const auto [worst, dt] = swing_error(0);
  // The leg swings ~1 rad in 0.3 s at accelerations ~30 rad/s^2; a first-order engine step of
  // 1 ms is off by ~ a dt t / 2 ~ 5 mrad. Allow 10 mrad.
  EXPECT_LT(worst, 0.01) << "worst joint error against the core model, rad";
  // And it is the step's error, not the model's: half the step, about half the error (first
  // order: 0.5; a model error would stay put). Allow up to 0.7.
  const auto [finer, half_dt] = swing_error(dt / 2);
  std::cout << "swing error " << worst << " rad at dt " << dt << " s, " << finer
            << " rad at dt / 2\n";
  EXPECT_NEAR(half_dt, dt / 2, 1e-15);
  EXPECT_LT(finer, 0.7 * worst) << "error at dt " << dt << ": " << worst
                                << " rad, at dt / 2: " << finer << " rad";
}

// 3. Standing still: the feet carry the weight, the joints the static model's torques.
//    Averaged over 3 s after 2 s of settling: a sequential-impulse engine (Bullet) keeps a
//    slow vertical oscillation of the body whose phase a short window would pick up.
struct StandingMeasurement {
  double mean_normal_sum = 0;         // N
  std::vector<double> mean_friction;  // N, per foot
  Eigen::VectorXd mean_torque_error;  // N m, per joint: sensed - (G - J^T F_sensed)
  int steps_without_contact = 0;
};

const StandingMeasurement& standing() {
  static const StandingMeasurement m = [] {
    const RobotModel& robot = kit::reference_hexapod();
    const Vector3d gravity(0, 0, -kG);
    World w(robot, gaitlab::Heightfield::flat(4, 0.25, 0, 0.8), standing_setup(robot));
    const auto control = stance_controller(robot, gravity);
    w.run(2.0, control);
    StandingMeasurement r;
    const std::size_t legs = robot.leg_count();
    r.mean_friction.assign(legs, 0.0);
    r.mean_torque_error = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.joint_count()));
    int samples = 0;
    w.run(3.0, control, [&](const RobotState& s) {
      ++samples;
      const Eigen::Matrix3d body = s.body.orientation.toRotationMatrix();
      for (std::size_t leg = 0; leg < legs; ++leg) {
        const gaitlab::FootContact& f = s.feet[leg];
        if (!f.in_contact) ++r.steps_without_contact;
        r.mean_normal_sum += f.normal_force.z();
        r.mean_friction[leg] += f.friction_force.norm();
        const gaitlab::LegModel& lm = robot.leg(leg);
        const Vector3d f_leg =
            (body * gaitlab::leg_rotation(lm)).transpose() * (f.normal_force + f.friction_force);
        const gaitlab::LegVector q = s.leg_q(leg);
        const gaitlab::LegVector model =
            gaitlab::gravity_torque(lm, q, gaitlab::gravity_in_leg_frame(lm, body, gravity)) -
            gaitlab::leg_jacobian(lm, q).transpose() * f_leg;
        r.mean_torque_error.segment(lm.first_joint, lm.joint_count()) += s.leg_torque(leg) - model;
      }
    });
    r.mean_normal_sum /= samples;
    for (double& f : r.mean_friction) f /= samples;
    r.mean_torque_error /= samples;
    return r;
  }();
  return m;
}

TEST(Conformance, StandingFeetCarryTheWeight) {
  const double weight = kit::reference_hexapod().total_mass() * kG;
  EXPECT_EQ(standing().steps_without_contact, 0) << "foot-steps without contact while standing";
  EXPECT_NEAR(standing().mean_normal_sum, weight, 0.01 * weight) << "mean sum of normal forces, N";
}

TEST(Conformance, StandingFeetNeedAlmostNoFriction) {
  const RobotModel& robot = kit::reference_hexapod();
  const double foot_load = robot.total_mass() * kG / robot.leg_count();
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    // Six feet on the ground are statically indeterminate: each engine's solver settles into
    // its own share of the load per foot, and static friction holds what the legs then push
    // sideways. 5% of a foot's load is 1/16 of what mu = 0.8 could hold: near zero, and far
    // from a slip.
    EXPECT_LT(standing().mean_friction[leg], 0.05 * foot_load)
        << robot.leg(leg).name << ": mean friction, N";
  }
}

TEST(Conformance, StandingJointTorquesMatchTheStaticModel) {
  // The model takes the force at the foot centre; the engine applies it at the contact point
  // one foot radius (12 mm) below, so a friction force f changes a torque by up to f r
  // (< 3 mN m with the friction bound above). 10 mN m is 4% of the femur's 0.24 N m.
  EXPECT_LT(standing().mean_torque_error.cwiseAbs().maxCoeff(), 0.01)
      << "largest mean joint torque error against G - J^T F, N m";
}

// 4. Friction: on a slope below atan(mu) the robot stays; above it slides. The slope is
//    made by tilting gravity about y (the same physics as tilting the ground).
double slide_on_slope(double slope, const RobotModel& robot = kit::reference_hexapod()) {
  const Vector3d gravity(kG * std::sin(slope), 0, -kG * std::cos(slope));
  gaitlab::WorldSetup setup = standing_setup(robot);
  setup.gravity = gravity;
  World w(robot, gaitlab::Heightfield::flat(6, 0.5, 0, 0.8), setup);
  const double x0 = w.state.body.position.x();
  w.run(1.0, stance_controller(robot, gravity));
  return w.state.body.position.x() - x0;
}

TEST(Conformance, FrictionHoldsBelowItsAngleAndSlidesAbove) {
  const double critical = std::atan(0.8);
  const double margin = 2.0 * std::numbers::pi / 180;  // the 2 degrees
  const double below = slide_on_slope(critical - margin);
  const double above = slide_on_slope(critical + margin);
  // Below: static friction, only the contacts' settling (< 1 mm). Above: the net
  // acceleration g (sin a - mu cos a) = 0.44 m/s^2 moves it ~0.2 m in 1 s; ask for 5 cm.
  EXPECT_LT(std::abs(below), 0.002) << "slid on a slope 2 degrees below atan(mu), m";
  EXPECT_GT(above, 0.05) << "slid on a slope 2 degrees above atan(mu), m";
}

// A foot's friction factor scales the terrain's coefficient: feet of factor 0.5 on mu 0.8
// hold and slide about atan(0.4) = 21.8 degrees, where the plain feet (above) hold firm.
TEST(Conformance, AFootsFrictionFactorScalesTheTerrains) {
  const RobotModel& reference = kit::reference_hexapod();
  std::vector<gaitlab::LegModel> legs = reference.legs();
  for (gaitlab::LegModel& leg : legs) leg.foot_friction = 0.5;
  const RobotModel half(reference.name(), reference.body(), legs, reference.source_file());
  const double critical = std::atan(0.5 * 0.8);
  const double margin = 2.0 * std::numbers::pi / 180;
  EXPECT_LT(std::abs(slide_on_slope(critical - margin, half)), 0.002)
      << "slid on a slope 2 degrees below atan(0.5 mu), m";
  // g (sin a - 0.4 cos a) at 2 degrees above is 0.36 m/s^2: ~0.18 m in 1 s; ask for 5 cm.
  EXPECT_GT(slide_on_slope(critical + margin, half), 0.05)
      << "slid on a slope 2 degrees above atan(0.5 mu), m";
}

// A backend declaring friction_bound keeps every contact point's friction within the
// friction pyramid (sqrt(2) mu times its normal force; the loads sum them point by point),
// also where a foot touches a bumpy mesh at several points; sliding reaches the limit, so
// the bound is tested at its edge. One that does not declare it must break it here (else
// it should declare it): ODE returns up to 30 times the bound at lightly loaded points.
TEST(Conformance, FootFrictionStaysInsideThePyramidWhereDeclared) {
  const RobotModel& robot = kit::reference_hexapod();
  const int n = 61;
  const double res = 0.05;
  std::vector<double> h(static_cast<std::size_t>(n) * n);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = -1.5 + ix * res, y = -1.5 + iy * res;
      h[static_cast<std::size_t>(iy) * n + ix] =
          0.015 * std::sin(2 * M_PI * x / 0.3) * std::cos(2 * M_PI * (y - 0.05) / 0.35);
    }
  }
  const double mu = 0.8;
  const gaitlab::Heightfield ground(n, n, res, {-1.5, -1.5}, h, mu);
  // Gravity tilted 4 degrees past atan(mu): the robot slides across the bumps.
  const double slope = std::atan(mu) + 4.0 * std::numbers::pi / 180;
  const Vector3d gravity(kG * std::sin(slope), 0, -kG * std::cos(slope));
  gaitlab::WorldSetup setup = standing_setup(robot);
  setup.gravity = gravity;
  setup.initial_body.position.z() += 0.03;
  World w(robot, ground, setup);
  double worst = 0;  // friction_load / (sqrt(2) mu normal_load)
  double highest_ratio = 0;
  int loaded = 0;
  w.run(1.0, stance_controller(robot, gravity), [&](const RobotState& s) {
    for (const auto& f : s.feet) {
      if (!f.in_contact || f.normal_load < 0.5) continue;
      ++loaded;
      worst = std::max(worst, f.friction_load / (std::sqrt(2.0) * mu * f.normal_load));
      highest_ratio = std::max(highest_ratio, f.friction_load / (mu * f.normal_load));
      // The loads sum what the vectors sum: never less than their norms.
      EXPECT_GE(f.normal_load, f.normal_force.norm() * (1 - 1e-12) - 1e-12);
      EXPECT_GE(f.friction_load, f.friction_force.norm() * (1 - 1e-12) - 1e-12);
    }
  });
  EXPECT_GT(loaded, 300) << "loaded foot contacts checked";
  EXPECT_GT(highest_ratio, 0.99) << "the slide never reached the friction limit";
  if (has(gaitlab::kCapFrictionBound)) {
    EXPECT_LE(worst, 1 + 1e-6) << "friction load over the pyramid's bound sqrt(2) mu N";
  } else {
    EXPECT_GT(worst, 1 + 1e-6) << "the backend keeps the friction bound: declare friction_bound";
  }
}

// 5. Heightfield: dropped at 100 random places on rough ground, every foot touches the
//    surface where the terrain says it is, and none falls through.
TEST(Conformance, FeetRestOnTheHeightfieldWhereverTheyLand) {
  const RobotModel& robot = kit::reference_hexapod();
  // Gentle rolling ground, 2 cm amplitude, 0.8 m wavelength, 5 cm cells: the engines'
  // triangles and the bilinear surface differ by < 1 mm there.
  const int n = 81;
  const double res = 0.05;
  std::vector<double> h(static_cast<std::size_t>(n) * n);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = -2 + ix * res, y = -2 + iy * res;
      // No symmetry in x or y, so a mirrored or shifted grid in an engine shows.
      h[static_cast<std::size_t>(iy) * n + ix] =
          0.02 * std::sin(2 * M_PI * x / 0.8) * std::cos(2 * M_PI * (y - 0.13) / 0.8) + 0.01 * x +
          0.006 * y;
    }
  }
  const gaitlab::Heightfield ground(n, n, res, {-2, -2}, h, 0.8);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  double worst = 0;
  int touching = 0;
  for (int drop = 0; drop < 100; ++drop) {
    gaitlab::WorldSetup setup = standing_setup(robot);
    const double x = u(rng), y = u(rng);
    setup.initial_body.position += Vector3d(x, y, ground.height(x, y) + 0.04);  // above any bump
    World w(robot, ground, setup);
    bool fell_through = false;
    int touching_late = 0;
    const auto total = static_cast<int>(std::lround(0.5 / w.backend->timestep()));
    int k = 0;
    w.run(0.5, stance_controller(robot, Vector3d(0, 0, -kG)), [&](const RobotState& s) {
      if (++k > total - 50) {  // the last 50 steps: landed, rocking at most
        for (const auto& f : s.feet) {
          if (!f.in_contact) continue;
          ++touching_late;
          worst = std::max(worst, std::abs(f.point.z() - ground.height(f.point.x(), f.point.y())));
        }
      }
      const Eigen::Matrix3d body = s.body.orientation.toRotationMatrix();
      for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
        // Every foot sphere, touching or not (a foot that fell through touches nothing),
        // stays above the surface: its centre at least its radius over the ground, less
        // 1 cm of penetration and the engines' triangles against the bilinear surface.
        const gaitlab::LegModel& lm = robot.leg(leg);
        const Vector3d centre =
            s.body.position +
            body * gaitlab::leg_to_body(lm, gaitlab::leg_forward_kinematics(lm, s.leg_q(leg)));
        const double surface = ground.height(centre.x(), centre.y());
        if (centre.z() < surface + lm.foot_radius - 0.01) {
          fell_through = true;
          std::cout << "t = " << s.time << " s: " << lm.name << " foot centre at "
                    << centre.transpose() << (s.feet[leg].in_contact ? " (touching)" : "")
                    << ", terrain there " << surface << "\n";
        }
      }
    });
    ASSERT_FALSE(fell_through) << "drop " << drop << " at (" << x << ", " << y << ")";
    touching += touching_late;
    EXPECT_GT(touching_late, 0) << "drop " << drop << ": no foot on the ground at the end";
    EXPECT_GT(w.state.body.position.z(), ground.height(x, y)) << "drop " << drop;
  }
  // Not a vacuous test: thousands of foot contacts were checked (about 2 feet per step rest
  // on the ground while a rigid stance rocks on uneven ground).
  EXPECT_GT(touching, 5000) << "foot contacts checked";
  EXPECT_LT(worst, 0.002) << "largest distance of a contact point from the terrain surface, m";
}

// 6. Determinism: the same setup gives the same sensor stream, bit for bit.
TEST(Conformance, TwoRunsGiveIdenticalSensorStreams) {
  const RobotModel& robot = kit::reference_hexapod();
  auto record = [&] {
    World w(robot, gaitlab::Heightfield::flat(4, 0.25, 0, 0.8), standing_setup(robot));
    std::vector<double> stream;
    w.run(0.5, stance_controller(robot, Vector3d(0, 0, -kG)), [&](const RobotState& s) {
      stream.insert(stream.end(), s.q.data(), s.q.data() + s.q.size());
      stream.insert(stream.end(), s.torque.data(), s.torque.data() + s.torque.size());
      for (int i = 0; i < 3; ++i) stream.push_back(s.body.position[i]);
      for (const auto& f : s.feet) {
        for (int i = 0; i < 3; ++i) stream.push_back(f.normal_force[i] + f.friction_force[i]);
      }
    });
    return stream;
  };
  const std::vector<double> first = record();
  const std::vector<double> second = record();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)), 0);
}

// 8. The actuator's speed: no command drives a joint past its robot file's speed. Two legs
//    hung by their body (fixed base), each coxa (a vertical axis: no gravity on it, no
//    damping) asked for far more than its peak torque of 1 N m while femur and tibia hold
//    their stance. The coxa speeds up to its 4 rad/s (1 N m on ~1.8e-3 kg m^2: in under
//    10 ms) and holds it. speed_limited_torque takes the step to the speed on the least
//    inertia the coxa moves (I_least, the leg as it stands), a little less than it moves
//    here (I), so the coxa passes its speed only in the step the prediction first crosses
//    it, by at most that step's acceleration h T / I = 0.55 rad/s times 1 - I_least / I
//    (0.08): 0.044 rad/s, within 2 % of 4 rad/s.
//    With a speed of 1e6 rad/s the same command takes it past 15 rad/s: the limit is what
//    holds it. Torque mode and the position servo; where the backend solves the servo with
//    the step (`servo: implicit`), that too. A backend that does not declare speed_limit must
//    let the joint past its speed here, else it should declare it.
// Its two legs, L1 and R1, at the front of the test kit's small robot.
constexpr const char* kTwoFrontLegs =
    "[{name: L1, mount: [0.12, 0.08, 0], yaw_deg: 45}, {name: R1, mount: [0.12, -0.08, 0], "
    "yaw_deg: -45}]";

RobotModel speed_test_robot(double coxa_speed) {
  return kit::small_legged_robot(
      "speed_test",
      "{coxa: {lower_deg: -120, upper_deg: 120, max_torque: 1, max_speed: " +
          std::to_string(coxa_speed) +
          "}, femur: {lower_deg: -90, upper_deg: 90, max_torque: 4, max_speed: 20}, tibia: "
          "{lower_deg: -160, upper_deg: 0, max_torque: 4, max_speed: 20}}",
      kTwoFrontLegs);
}

// The coxae's peak rate over 0.04 s, driven as test 8 says.
double coxa_peak_rate(double coxa_speed, JointCommand::Mode mode, const std::string& params) {
  const RobotModel robot = speed_test_robot(coxa_speed);
  gaitlab::WorldSetup setup;
  setup.fixed_base = true;
  setup.initial_body.position = {0, 0, 1.0};
  World w(robot, gaitlab::Heightfield::flat(4, 0.5, 0, 0.8), setup, params);
  const Eigen::VectorXd stance = robot.standing_q();
  double peak = 0;
  w.run(
      0.04,
      [&](const RobotState& s, JointCommand& c) {
        c.mode = mode;
        c.target_position = stance;
        c.target_velocity = Eigen::VectorXd::Zero(stance.size());
        c.torque = 40.0 * (stance - s.q) - 0.5 * s.qd;
        for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
          const Eigen::Index coxa = robot.leg(leg).first_joint;
          c.target_position[coxa] = stance[coxa] + 3.0;  // the PD asks 40 x 3 N m
          c.torque[coxa] = 10.0;
        }
      },
      [&](const RobotState& s) {
        for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
          peak = std::max(peak, std::abs(s.qd[robot.leg(leg).first_joint]));
        }
      });
  return peak;
}

TEST(Conformance, NoCommandDrivesAJointPastItsSpeed) {
  if (!has(gaitlab::kCapFixedBase)) GTEST_SKIP() << "the backend has no fixed_base capability";
  const bool declared = has(gaitlab::kCapSpeedLimit);
  YAML::Node base = YAML::Load(g_params);
  base["servo_kp"] = 40.0;
  base["servo_kd"] = 0.5;
  std::vector<std::pair<std::string, std::string>> servos = {{"explicit", ""}};
  const auto module = kit::load_module(g_module_path);
  const gaitlab::PluginDescriptor& d = module->descriptor();
  for (std::uint32_t k = 0; k < d.param_count; ++k) {
    if (std::string(d.params[k].name) == "servo")
      servos = {{"explicit", "explicit"}, {"implicit", "implicit"}};
  }
  for (const auto& [label, servo] : servos) {
    YAML::Node params = YAML::Clone(base);
    if (!servo.empty()) params["servo"] = servo;
    YAML::Emitter out;
    out << YAML::Flow << params;
    for (const JointCommand::Mode mode :
         {JointCommand::Mode::Torque, JointCommand::Mode::PositionServo}) {
      const char* name = mode == JointCommand::Mode::Torque ? "torque" : "position servo";
      const double peak = coxa_peak_rate(4.0, mode, out.c_str());
      std::cout << name << " (" << label << "): peak coxa rate " << peak << " rad/s (limit 4)\n";
      if (!declared) {
        EXPECT_GT(peak, 4.0 * 1.02) << name << ": the backend holds the speed: declare speed_limit";
        continue;
      }
      EXPECT_LE(peak, 4.0 * 1.02) << name << ", " << label;
      EXPECT_GE(peak, 4.0 * 0.98) << name << ", " << label;
      EXPECT_GT(coxa_peak_rate(1e6, mode, out.c_str()), 15.0)
          << name << ", " << label << ": without the limit";
    }
  }
}

// 7. Divergence: absurd positive-feedback gains on unlimited actuators (torque and speed)
//    blow the simulation up; the core's check finds it and names the quantity before any NaN is
//    used.
TEST(Conformance, AnUnstableSimulationIsDetected) {
  const RobotModel robot = kit::small_legged_robot(
      "unlimited",
      "{coxa: {lower_deg: -360, upper_deg: 360, max_torque: 1e12, max_speed: 1e12}, femur: "
      "{lower_deg: -360, upper_deg: 360, max_torque: 1e12, max_speed: 1e12}, tibia: "
      "{lower_deg: -360, upper_deg: 360, max_torque: 1e12, max_speed: 1e12}}",
      kTwoFrontLegs);
  gaitlab::WorldSetup setup;
  setup.initial_body.position = {0, 0, 1.0};
  World w(robot, gaitlab::Heightfield::flat(4, 0.5, 0, 0.8), setup);
  std::optional<std::string> diverged;
  int steps = 0;
  const auto steps_max = static_cast<int>(std::lround(2.0 / w.backend->timestep()));
  while (!diverged && steps < steps_max) {
    JointCommand c;
    c.mode = JointCommand::Mode::Torque;
    c.torque = 1e6 * (w.state.q - Eigen::VectorXd::Constant(w.state.q.size(), 0.0)) +
               Eigen::VectorXd::Constant(w.state.q.size(), 1.0);
    w.backend->apply(c);
    ++steps;
    try {
      w.backend->step();
    } catch (const gaitlab::DivergenceError& e) {
      diverged = e.what();  // the engine's own check found it first
      break;
    }
    w.backend->read(w.state);
    diverged = gaitlab::find_divergence(robot, w.state);
  }
  ASSERT_TRUE(diverged.has_value()) << "2 s of positive feedback at 1e6 N m/rad did not diverge";
  std::cout << "diverged after " << steps << " steps: " << *diverged << "\n";
  // Found at the first step past a bound, and before any NaN: the message is "QUANTITY =
  // VALUE" for a quantity of this robot, with a finite value beyond its bound. An engine
  // that checks its accelerations (MuJoCo's bound is 1e10) may name one of those, through
  // gaitlab::DivergenceError from step().
  std::set<std::string> quantities;
  for (const char* body : {"body position", "body velocity", "body angular velocity",
                           "body acceleration", "body angular acceleration"}) {
    for (const char* axis : {".x", ".y", ".z"}) quantities.insert(std::string(body) + axis);
  }
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    for (const char* what : {" angle", " rate", " torque", " acceleration"})
      quantities.insert("joint " + robot.joint(j).name + what);
  }
  for (const gaitlab::LegModel& leg : robot.legs()) {
    for (const char* force : {" foot normal force", " foot friction force"}) {
      for (const char* axis : {".x", ".y", ".z"}) quantities.insert(leg.name + force + axis);
    }
  }
  const std::size_t equals = diverged->find(" = ");
  ASSERT_NE(equals, std::string::npos) << *diverged;
  EXPECT_EQ(quantities.count(diverged->substr(0, equals)), 1u) << *diverged;
  const double value = std::stod(diverged->substr(equals + 3));
  EXPECT_TRUE(std::isfinite(value)) << *diverged;
  EXPECT_GT(std::abs(value), 1e3) << *diverged << ": beyond a bound (the least is 1e3 m/s)";
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc == 4 && std::string(argv[2]) == "--params") g_params = argv[3];
  if (argc != 2 && !(argc == 4 && g_params != "{}")) {
    std::cerr << "usage: gaitlab-conformance MODULE [--params YAML] [gtest options]\n"
                 "  runs the physics conformance suite against the backend module at MODULE,\n"
                 "  on its default params or on YAML (\"{cone: pyramidal}\")\n";
    return 2;
  }
  g_module_path = argv[1];
  try {
    kit::create<gaitlab::PhysicsBackend>(kit::load_module(g_module_path), g_params);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return RUN_ALL_TESTS();
}
