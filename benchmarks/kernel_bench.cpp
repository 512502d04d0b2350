// The robot model's kernels, all six legs of the reference hexapod per iteration: ns per
// call, and each kernel's cost as a ratio to forward kinematics measured in the same run.
// Each kernel twice: the chapter's analytic form (what a leg of its topology gets), and the
// chain:: form any leg gets (Chain...), on the same legs and postures.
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

namespace chain = gaitlab::chain;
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
  run_all_legs(
      s, [](const LegModel& l, const Inputs& i, int k) { return chain::mass_matrix(l, i.q[k]); });
}
void BM_ChainCoriolis(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::coriolis_torque(l, i.q[k], i.qd[k]);
  });
}
void BM_ChainGravity(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::gravity_torque(l, i.q[k], i.gravity);
  });
}
void BM_ChainInverseDynamics(benchmark::State& s) {
  run_all_legs(s, [](const LegModel& l, const Inputs& i, int k) {
    return chain::inverse_dynamics(l, i.q[k], i.qd[k], i.qdd[k], i.gravity, i.force[k]);
  });
}

BENCHMARK(BM_ForwardKinematics);
BENCHMARK(BM_InverseKinematics);
BENCHMARK(BM_Jacobian);
BENCHMARK(BM_JacobianDot);
BENCHMARK(BM_MassMatrix);
BENCHMARK(BM_Coriolis);
BENCHMARK(BM_Gravity);
BENCHMARK(BM_InverseDynamics);
BENCHMARK(BM_ChainForwardKinematics);
BENCHMARK(BM_ChainInverseKinematics);
BENCHMARK(BM_ChainJacobian);
BENCHMARK(BM_ChainJacobianDot);
BENCHMARK(BM_ChainMassMatrix);
BENCHMARK(BM_ChainCoriolis);
BENCHMARK(BM_ChainGravity);
BENCHMARK(BM_ChainInverseDynamics);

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
    std::printf("\n%-24s %12s %12s %10s %14s\n", "kernel (one leg)", "ns per call", "6 legs, ns",
                "x FK", "x analytic");
    for (const std::string& name : order_) {
      const double ns = ns_per_leg_[name];
      // A chain kernel beside its analytic twin: BM_ChainX against BM_X.
      const bool chain = name.rfind("BM_Chain", 0) == 0;
      const auto twin = ns_per_leg_.find("BM_" + name.substr(8));
      std::printf("%-24s %12.1f %12.1f %10.2f", name.substr(3).c_str(), ns, 6 * ns,
                  ns / base->second);
      if (chain && twin != ns_per_leg_.end()) std::printf(" %14.2f", ns / twin->second);
      std::printf("\n");
    }
  }

 private:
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
