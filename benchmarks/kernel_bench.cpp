// The robot model's kernels, all six legs of the reference hexapod per iteration: ns per
// call, and each kernel's cost as a ratio to forward kinematics measured in the same run.
// Each kernel twice: on the chapter's closed-form frames (what a leg of its topology gets),
// and on the chain's frames any leg gets (Chain...), on the same legs and postures; the
// chapter's Lagrange-Euler dynamics for reference; and a whole control step's kernels from
// one set of frames, against the target of the performance work (<= 1 us for six legs).
//   build/release/bin/gaitlab_kernel_bench
#include <benchmark/benchmark.h>

#include <array>
#include <iostream>
#include <map>
#include <random>

#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"

namespace {

using Eigen::Vector3d;
using gaitlab::LegModel;
namespace chain = gaitlab::chain;

constexpr int kPostures = 1024;  // cycled through so no result can be folded at compile time

struct Inputs {
  std::array<Vector3d, kPostures> q, qd, qdd, foot, force;
  std::array<gaitlab::LegVector, kPostures> seed;  // q nudged by up to 0.05 rad: a warm start
  Vector3d gravity{0, 0, -gaitlab::kStandardGravity};
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> coxa(-0.8, 0.8), femur(-0.5, 0.8), tibia(-2.2, -1.0),
        rate(-3, 3);
    const LegModel& leg = gaitlab::testing::reference_hexapod().leg(0);
    for (int k = 0; k < kPostures; ++k) {
      i.q[k] = {coxa(rng), femur(rng), tibia(rng)};
      i.qd[k] = {rate(rng), rate(rng), rate(rng)};
      i.qdd[k] = 10 * i.qd[k];
      i.foot[k] = gaitlab::leg_forward_kinematics(leg, i.q[k]);
      i.force[k] = {rate(rng), rate(rng), 5 + rate(rng)};
      i.seed[k] = i.q[k] + 0.05 / 3 * Vector3d(rate(rng), rate(rng), rate(rng));
    }
    return i;
  }();
  return in;
}

template <class Kernel>
void run_all_legs(benchmark::State& state, Kernel kernel) {
  const auto& robot = gaitlab::testing::reference_hexapod();
  const Inputs& in = inputs();
  int k = 0;
  for (auto _ : state) {
    for (const LegModel& leg : robot.legs()) {
      benchmark::DoNotOptimize(kernel(leg, in, k));
      k = (k + 1) % kPostures;
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(robot.leg_count()));
}

void BM_Frames(benchmark::State& s) {
  run_all_legs(
      s, [](const LegModel& l, const Inputs& i, int k) { return gaitlab::leg_frames(l, i.q[k]); });
}
void BM_ChainFrames(benchmark::State& s) {
  run_all_legs(s,
               [](const LegModel& l, const Inputs& i, int k) { return chain::frames(l, i.q[k]); });
}
void BM_ForwardKinematics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::leg_forward_kinematics(l, i.q[k]);
  });
}
void BM_InverseKinematics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::leg_inverse_kinematics(l, i.foot[k]);
  });
}
void BM_Jacobian(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::leg_jacobian(l, i.q[k]);
  });
}
void BM_JacobianDot(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::leg_jacobian_dot(l, i.q[k], i.qd[k]);
  });
}
void BM_MassMatrix(benchmark::State& s) {
  run_all_legs(
      s, [](const LegModel& l, const Inputs& i, int k) { return gaitlab::mass_matrix(l, i.q[k]); });
}
void BM_Coriolis(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::coriolis_torque(l, i.q[k], i.qd[k]);
  });
}
void BM_Gravity(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::gravity_torque(l, i.q[k], i.gravity);
  });
}
void BM_InverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::inverse_dynamics(l, i.q[k], i.qd[k], i.qdd[k], i.gravity, i.force[k]);
  });
}

void BM_ChainForwardKinematics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::forward_kinematics(l, i.q[k]);
  });
}
void BM_ChainInverseKinematics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::inverse_kinematics(l, i.foot[k], i.seed[k]);
  });
}
void BM_ChainJacobian(benchmark::State& s) {
  run_all_legs(
      s, [](const LegModel& l, const Inputs& i, int k) { return chain::jacobian(l, i.q[k]); });
}
void BM_ChainJacobianDot(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::jacobian_dot(l, i.q[k], i.qd[k]);
  });
}
void BM_ChainMassMatrix(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::mass_matrix(l, chain::frames(l, i.q[k]));
  });
}
void BM_ChainCoriolis(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::bias_torque(l, chain::frames(l, i.q[k]), i.qd[k], Vector3d::Zero());
  });
}
void BM_ChainGravity(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::bias_torque(l, chain::frames(l, i.q[k]), gaitlab::LegVector::Zero(3),
                                i.gravity);
  });
}
void BM_ChainInverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return gaitlab::inverse_dynamics(l, chain::frames(l, i.q[k]), i.qd[k], i.qdd[k], i.gravity,
                                     i.force[k]);
  });
}

// The chapter's Lagrange-Euler forms (eq. 37-48), the reference the kernels above are
// tested against.
namespace yaw_pitch_pitch = gaitlab::yaw_pitch_pitch;
void BM_LagrangeEulerMassMatrix(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return yaw_pitch_pitch::mass_matrix(l, i.q[k]);
  });
}
void BM_LagrangeEulerCoriolis(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return yaw_pitch_pitch::coriolis_torque(l, i.q[k], i.qd[k]);
  });
}
void BM_LagrangeEulerInverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return yaw_pitch_pitch::inverse_dynamics(l, i.q[k], i.qd[k], i.qdd[k], i.gravity, i.force[k]);
  });
}

// Everything one control step needs of a leg, from one set of frames: J, J-dot, M and
// H + G (a computed-torque law's terms), or the inverse dynamics directly.
struct StepTerms {
  gaitlab::LegJacobian j, jd;
  gaitlab::LegMatrix m;
  gaitlab::LegVector bias;
};
template <class Frames>
StepTerms step_terms(const LegModel& l, const Inputs& i, int k, Frames frames_of) {
  const gaitlab::LegFrames f = frames_of(l, i.q[k]);
  gaitlab::LegDynamicsTerms d = gaitlab::dynamics_terms(l, f, i.qd[k], i.gravity);
  return {gaitlab::jacobian(f), gaitlab::jacobian_dot(f, i.qd[k]), std::move(d.mass),
          std::move(d.bias)};
}
void BM_ControlStep(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return step_terms(l, i, k, [](const LegModel& m, const gaitlab::LegVector& q) {
      return gaitlab::leg_frames(m, q);
    });
  });
}
void BM_ChainControlStep(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return step_terms(l, i, k, [](const LegModel& m, const gaitlab::LegVector& q) {
      return chain::frames(m, q);
    });
  });
}
void BM_ControlStepInverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    const gaitlab::LegFrames f = gaitlab::leg_frames(l, i.q[k]);
    return std::make_pair(gaitlab::jacobian(f), gaitlab::inverse_dynamics(l, f, i.qd[k], i.qdd[k],
                                                                          i.gravity, i.force[k]));
  });
}
void BM_ChainControlStepInverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    const gaitlab::LegFrames f = chain::frames(l, i.q[k]);
    return std::make_pair(gaitlab::jacobian(f), gaitlab::inverse_dynamics(l, f, i.qd[k], i.qdd[k],
                                                                          i.gravity, i.force[k]));
  });
}

BENCHMARK(BM_ForwardKinematics);
BENCHMARK(BM_Frames);
BENCHMARK(BM_InverseKinematics);
BENCHMARK(BM_Jacobian);
BENCHMARK(BM_JacobianDot);
BENCHMARK(BM_MassMatrix);
BENCHMARK(BM_Coriolis);
BENCHMARK(BM_Gravity);
BENCHMARK(BM_InverseDynamics);
BENCHMARK(BM_ChainForwardKinematics);
BENCHMARK(BM_ChainFrames);
BENCHMARK(BM_ChainInverseKinematics);
BENCHMARK(BM_ChainJacobian);
BENCHMARK(BM_ChainJacobianDot);
BENCHMARK(BM_ChainMassMatrix);
BENCHMARK(BM_ChainCoriolis);
BENCHMARK(BM_ChainGravity);
BENCHMARK(BM_ChainInverseDynamics);
BENCHMARK(BM_LagrangeEulerMassMatrix);
BENCHMARK(BM_LagrangeEulerCoriolis);
BENCHMARK(BM_LagrangeEulerInverseDynamics);
BENCHMARK(BM_ControlStep);
BENCHMARK(BM_ChainControlStep);
BENCHMARK(BM_ControlStepInverseDynamics);
BENCHMARK(BM_ChainControlStepInverseDynamics);

// Prints the usual table, then ns per leg and the ratio of each kernel to forward
// kinematics, the baseline measured in this same run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ns_per_leg_[r.benchmark_name()] = r.GetAdjustedRealTime() / 6.0;
        order_.push_back(r.benchmark_name());
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto base = ns_per_leg_.find("BM_ForwardKinematics");
    if (base == ns_per_leg_.end()) return;
    std::printf("\n%-32s %12s %12s %10s %14s\n", "kernel (one leg)", "ns per call", "6 legs, ns",
                "x FK", "x analytic");
    for (const std::string& name : order_) {
      const double ns = ns_per_leg_[name];
      // A chain kernel beside its analytic twin: BM_ChainX against BM_X.
      const bool chain = name.rfind("BM_Chain", 0) == 0;
      const auto twin = ns_per_leg_.find("BM_" + name.substr(8));
      std::printf("%-32s %12.1f %12.1f %10.2f", name.substr(3).c_str(), ns, 6 * ns,
                  ns / base->second);
      if (chain && twin != ns_per_leg_.end()) std::printf(" %14.2f", ns / twin->second);
      std::printf("\n");
    }
    print_control_step("\ncontrol step, six legs (frames, J, J-dot, M, H + G)", "ControlStep");
    print_control_step(
        "control step, six legs, as computed torque takes it (frames, J, inverse dynamics)",
        "ControlStepInverseDynamics");
  }

 private:
  // A control step's six legs against the microsecond, and its chain twin against the analytic.
  void print_control_step(const char* label, const std::string& name) {
    const auto step = ns_per_leg_.find("BM_" + name);
    const auto chain_step = ns_per_leg_.find("BM_Chain" + name);
    if (step == ns_per_leg_.end() || chain_step == ns_per_leg_.end()) return;
    std::printf(
        "%s: %.0f ns (target <= 1000); chain path %.0f ns = %.2f x the analytic "
        "(target <= 1.5)\n",
        label, 6 * step->second, 6 * chain_step->second, chain_step->second / step->second);
  }

  std::map<std::string, double> ns_per_leg_;
  std::vector<std::string> order_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
