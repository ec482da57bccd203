// What the benchmarks share: pre-drawn random states (so that no row times the same state over and over), and q''
// through Model::forwardDynamics over them, as an integrator calls it, and MuJoCo's mj_forward over them.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
namespace bench
{
constexpr int kStates = 1024;

/// kStates states of n coordinates: angles in [-1, 1], rates in [-2, 2], the same for the same n.
struct RandomStates
{
  std::vector<Eigen::VectorXd> q, qd;
  explicit RandomStates(int n)
  {
    std::mt19937_64 rng(static_cast<unsigned>(n));
    std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-2.0, 2.0);
    for (int s = 0; s < kStates; ++s)
    {
      q.emplace_back(n);
      qd.emplace_back(n);
      for (int j = 0; j < n; ++j)
      {
        q.back()[j] = angle(rng);
        qd.back()[j] = rate(rng);
      }
    }
  }
};

/// One q'' per iteration, state after state.
inline void timeForwardDynamics(benchmark::State& state, const Model& model)
{
  const int n = model.coordinateCount();
  const RandomStates states(n);
  const auto workspace = model.makeWorkspace();
  Eigen::VectorXd qdd(n), force(n);
  double lagrangian = 0.0;
  int s = 0;
  for (auto _ : state)
  {
    model.forwardDynamics(*workspace, states.q[s].data(), states.qd[s].data(), 0.0, nullptr, nullptr, qdd.data(),
                          force.data(), &lagrangian);
    benchmark::DoNotOptimize(qdd.data());
    s = (s + 1) % kStates;
  }
}

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
/// One mj_forward per iteration on MuJoCo's model `m` (nv coordinates), state after state; deletes m.
inline void timeMujocoForward(benchmark::State& state, mjModel* m)
{
  mjData* d = mj_makeData(m);
  const RandomStates states(m->nv);
  int s = 0;
  for (auto _ : state)
  {
    for (int j = 0; j < m->nv; ++j)
    {
      d->qpos[j] = states.q[s][j];
      d->qvel[j] = states.qd[s][j];
    }
    mj_forward(m, d);
    benchmark::DoNotOptimize(d->qacc);
    s = (s + 1) % kStates;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}
#endif

}  // namespace bench
}  // namespace lagrangian_sim
