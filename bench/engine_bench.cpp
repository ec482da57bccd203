// Benchmarks of the evaluator and the integrators (Google Benchmark). Not a test: timing goals live here, not in the
// test suite.
//
//  * q'' per call, on 1,024 pre-drawn random states so that nothing is constant-folded: the built-in nodes' model
//    (builtin/, the compiled model of the C++ definitions, through Model) and the same system's file (file/) vs the
//    hand-written closed form of test/closed_form.h (closed_form/); target: within 2x of it. Beside them the
//    dual-number oracle of test/oracle/ (engine_particle/, engine_hessian/) and the compiled equations alone.
//  * Start-up: a built-in system's two formulations and a system file, derived and compiled.
//  * Integrator throughput: simulated seconds per wall-clock second at 1 kHz output steps.
//
// Run: build/devel/lib/lagrangian_sim/lagrangian_sim_bench (or scripts/bench). After the usual output it prints
// Markdown tables with the ratios (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "closed_form.h"
#include "oracle/lagrangian_engine.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/expression_compiler.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/symbolic/system_file.h"

using namespace lagrangian_sim;

namespace
{
constexpr int kStates = 1024;

template <int N, int I>
struct Samples
{
  std::vector<Eigen::Matrix<double, N, 1>> q, qd;
  std::vector<Eigen::Matrix<double, I, 1>> u;
};

template <int N, int I>
Samples<N, I> draw(double q_lo, double q_hi)
{
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> qdist(q_lo, q_hi), vdist(-3.0, 3.0), fdist(-10.0, 10.0);
  Samples<N, I> s;
  for (int i = 0; i < kStates; ++i)
  {
    Eigen::Matrix<double, N, 1> q, qd;
    Eigen::Matrix<double, I, 1> u;
    for (int j = 0; j < N; ++j)
    {
      q[j] = qdist(rng);
      qd[j] = vdist(rng);
    }
    for (int k = 0; k < I; ++k)
      u[k] = fdist(rng);
    s.q.push_back(q);
    s.qd.push_back(qd);
    s.u.push_back(u);
  }
  return s;
}

const auto kCartSamples = draw<2, 1>(0.2, 3.0);
const auto kSpringSamples = draw<2, 2>(0.2, 3.0);
const auto kAtwoodSamples = draw<1, 1>(0.2, 1.8);

template <class System, class Samples>
void engineAcceleration(benchmark::State& state, Derivation derivation, const Samples& s)
{
  const LagrangianEngine<System> engine(System(), derivation);
  int i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(engine.acceleration(s.q[i], s.qd[i], 0.0, s.u[i]));
    i = (i + 1) & (kStates - 1);
  }
}

void closedFormCart(benchmark::State& state)
{
  const CartPendulum<> p;
  int i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(closed_form::cartPendulum(p, kCartSamples.q[i], kCartSamples.qd[i], kCartSamples.u[i][0]));
    i = (i + 1) & (kStates - 1);
  }
}
void closedFormSpring(benchmark::State& state)
{
  const SpringPendulum<> p;
  int i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(closed_form::springPendulum(p, kSpringSamples.q[i], kSpringSamples.qd[i],
                                                         kSpringSamples.u[i][0], kSpringSamples.u[i][1]));
    i = (i + 1) & (kStates - 1);
  }
}
void closedFormAtwood(benchmark::State& state)
{
  const AtwoodMachine<> p;
  int i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(closed_form::atwoodMachine(p, kAtwoodSamples.u[i][0]));
    i = (i + 1) & (kStates - 1);
  }
}

// q'' from the system's symbolic equations M q'' + b = 0 compiled into one straight-line program (parameters folded
// in as constants), then solved: the fast path a system given as data would take.
struct SymbolicEquations
{
  std::vector<GiNaC::symbol> inputs;  ///< q, q', u
  std::vector<GiNaC::ex> outputs;     ///< M row-major, then b
};

template <template <class> class SystemT>
SymbolicEquations symbolicEquations(const char* name)
{
  DefaultParameters defaults;
  SymbolicOptions options;
  const std::shared_ptr<const Model> model = makeModel(name, defaults);
  for (const auto& p : model->description().parameters)
    options.values[p.name] = p.default_value;
  const SymbolicDerivation d = deriveSymbolic<SystemT>(options);
  std::vector<GiNaC::symbol> inputs;
  for (const auto* group : {&d.q, &d.qd, &d.inputs})
    inputs.insert(inputs.end(), group->begin(), group->end());
  return {inputs, d.equationsOfMotion()};
}

// The same equations evaluated by GiNaC itself (substitution and evalf), as a system given as data would be without
// the compiler.
template <int N, int I>
void ginacAcceleration(benchmark::State& state, const std::vector<GiNaC::ex>& equations,
                       const std::vector<GiNaC::symbol>& inputs, const Samples<N, I>& s)
{
  int i = 0;
  for (auto _ : state)
  {
    GiNaC::exmap at;
    for (int j = 0; j < N; ++j)
    {
      at[inputs[j]] = s.q[i][j];
      at[inputs[N + j]] = s.qd[i][j];
    }
    for (int k = 0; k < I; ++k)
      at[inputs[2 * N + k]] = s.u[i][k];
    double out[N * N + N];
    for (int k = 0; k < N * N + N; ++k)
      out[k] = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(equations[k].subs(at))).to_double();
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kStates - 1);
  }
}

template <int N, int I>
void compiledAcceleration(benchmark::State& state, const ExpressionProgram& program, const Samples<N, I>& s)
{
  std::vector<double> in(static_cast<std::size_t>(program.inputCount())),
      out(static_cast<std::size_t>(program.outputCount())),
      registers(static_cast<std::size_t>(program.registerCount()));
  int i = 0;
  for (auto _ : state)
  {
    for (int j = 0; j < N; ++j)
    {
      in[j] = s.q[i][j];
      in[N + j] = s.qd[i][j];
    }
    for (int k = 0; k < I; ++k)
      in[2 * N + k] = s.u[i][k];
    program.evaluate(in.data(), out.data(), registers.data());
    Eigen::Matrix<double, N, 1> qdd;
    if constexpr (N == 1)
      qdd[0] = -out[1] / out[0];
    else
    {
      // Cramer's rule on the row-major 2 x 2 M.
      const double det = out[0] * out[3] - out[1] * out[2];
      qdd[0] = (-out[4] * out[3] + out[5] * out[1]) / det;
      qdd[1] = (-out[5] * out[0] + out[4] * out[2]) / det;
    }
    benchmark::DoNotOptimize(qdd);
    i = (i + 1) & (kStates - 1);
  }
}

// 20 simulated seconds at 1 kHz output with no input, from a large-amplitude state, in the formulation and with the
// integrator given (CVODE Adams on the minimal formulation by default).
void throughput(benchmark::State& state, const Formulations& models, const State& initial,
                Formulation formulation = Formulation::kMinimal, const IntegratorOptions& options = {})
{
  double simulated = 0.0;
  for (auto _ : state)
  {
    Simulation sim(models, formulation, options, initial);
    for (int k = 1; k <= 20000; ++k)
      sim.advanceTo(k * 1e-3);
    simulated += sim.time();
    benchmark::DoNotOptimize(sim.state().position[0]);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
// What the simulator node does at real_time_factor 0, without ROS: its default integrator and tolerances (CVODE Adams
// at 1e-12, at most 10000 steps per output step), from its default state, output every 0.01 s with the sample's
// dynamics (energies, generalised forces) computed at each boundary. bench/node_bench.py sets the node's fast mode
// against this, in the same run.
void nodeAlone(benchmark::State& state, const Formulations& models)
{
  IntegratorOptions options;
  options.max_steps = 10000;
  const SystemDescription& d = models.minimal->description();
  const auto vec = [](const std::vector<double>& v)
  { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval(); };
  const State initial{vec(d.default_position), vec(d.default_velocity)};
  double simulated = 0.0;
  for (auto _ : state)
  {
    Simulation sim(models, Formulation::kMinimal, options, initial);
    try
    {
      for (int k = 1; k <= 2000; ++k)
      {
        const Dynamics sample = sim.dynamics();
        benchmark::DoNotOptimize(sample.kinetic_energy);
        sim.advanceTo(k * 0.01);
      }
    }
    catch (const IntegrationError&)  // Atwood's mass reaches the pulley at 8.2 s: the run ends there
    {
    }
    simulated += sim.time();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void cvodeThroughput(benchmark::State& state, const std::shared_ptr<const Model>& model, const State& initial)
{
  throughput(state, Formulations{model, nullptr, {}}, initial);
}
template <class System>
void cvodeThroughput(benchmark::State& state, const State& initial, System system = System())
{
  cvodeThroughput(state, compileBuiltIn(system), initial);
}

/// Both formulations of `system`, with the same parameters.
template <class System>
Formulations formulationsOf(const System& system)
{
  typename System::ConstrainedFormulation constrained;
  static_cast<System&>(constrained) = system;
  return {compileBuiltIn(system), compileBuiltIn(constrained), {}};
}

IntegratorOptions ida()
{
  IntegratorOptions o;
  o.type = IntegratorType::kIda;
  return o;
}
IntegratorOptions variational(long order)
{
  IntegratorOptions o;
  o.type = IntegratorType::kVariational;
  o.variational_order = order;
  return o;
}

// IDA on the constrained formulation, the variational integrator of orders 2, 4 and 6 at its default 1 ms step, and
// its constrained (RATTLE) step of order 2.
template <class System>
void otherIntegrators(const char* name, const State& initial, System system = System())
{
  const Formulations models = formulationsOf(system);
  benchmark::RegisterBenchmark((std::string("ida_constrained/") + name).c_str(), [=](benchmark::State& s)
                               { throughput(s, models, initial, Formulation::kConstrained, ida()); })
      ->Unit(benchmark::kMillisecond);
  for (long order : {2L, 4L, 6L})
    benchmark::RegisterBenchmark((std::string("variational") + std::to_string(order) + "/" + name).c_str(),
                                 [=](benchmark::State& s)
                                 { throughput(s, models, initial, Formulation::kMinimal, variational(order)); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((std::string("variational2_constrained/") + name).c_str(), [=](benchmark::State& s)
                               { throughput(s, models, initial, Formulation::kConstrained, variational(2)); })
      ->Unit(benchmark::kMillisecond);
}

// q'' through a model, on the same states as the engine and the closed form: a system read from its file
// (system_files/<name>.yaml; the compiled model the generic node runs, with its Cholesky solve of M q'' = -b, called as
// a CompiledModel), or a built-in system's model as makeModel gives it to the built-in nodes (called through Model, as
// the simulation calls it).
template <class ModelT, class Samples>
void modelAcceleration(benchmark::State& state, const ModelT& model, const Samples& s)
{
  Eigen::VectorXd qdd(model.coordinateCount()), force(model.coordinateCount());
  double lagrangian = 0.0;
  int i = 0;
  const std::unique_ptr<ModelWorkspace> workspace = model.makeWorkspace();  // the caller's, as the simulation's
  for (auto _ : state)
  {
    model.forwardDynamics(*workspace, s.q[i].data(), s.qd[i].data(), 0.0, s.u[i].data(), nullptr, qdd.data(),
                          force.data(), &lagrangian);
    benchmark::DoNotOptimize(qdd.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kStates - 1);
  }
}

State fileInitialState(const SystemFile& f)
{
  const auto n = static_cast<Eigen::Index>(f.initial_position.size());
  return State{Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), n),
               Eigen::Map<const Eigen::VectorXd>(f.initial_velocity.data(), n)};
}

std::shared_ptr<const CompiledModel> fileModel(const char* name)
{
  // As the nodes find them: from the source tree in a devel space, from share/ in an install space.
  return compileSystemModel(readSystemFile(std::string("package://lagrangian_sim/system_files/") + name + ".yaml"));
}

// A built-in node's model start-up: both formulations derived symbolically from the C++ definition and compiled
// (makeFormulations, what the built-in nodes do before they run).
void builtInStartup(benchmark::State& state, const char* name)
{
  for (auto _ : state)
  {
    DefaultParameters defaults;
    benchmark::DoNotOptimize(makeFormulations(name, defaults));
  }
}

// A system file's start-up: read, validate, derive and compile (what the generic node does before it runs).
void fileStartup(benchmark::State& state, const char* name)
{
  for (auto _ : state)
    benchmark::DoNotOptimize(fileModel(name));
}

// The symbolic derivation a node does once at start (and the equations tool per call), with its text rendering.
template <template <class> class SystemT>
void symbolicDerivation(benchmark::State& state)
{
  for (auto _ : state)
    benchmark::DoNotOptimize(deriveSymbolic<SystemT>().text());
}

State makeState(std::vector<double> q, std::vector<double> qd)
{
  return State{Eigen::Map<Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())),
               Eigen::Map<Eigen::VectorXd>(qd.data(), static_cast<Eigen::Index>(qd.size()))};
}

// What differs between the Google Benchmark versions in use (1.5.0 on Ubuntu focal to 1.8 on noble): a run's name is
// a member before 1.5.1 and a function after; a failed run is error_occurred before 1.8 and skipped from 1.8.
template <typename Run>
auto runName(const Run& r, int) -> decltype(std::string(r.benchmark_name()))
{
  return r.benchmark_name();
}
template <typename Run>
std::string runName(const Run& r, long)
{
  return r.benchmark_name;
}
template <typename Run>
auto runFailed(const Run& r, int) -> decltype(bool(r.error_occurred))
{
  return r.error_occurred;
}
template <typename Run>
bool runFailed(const Run& r, long)
{
  return r.skipped != 0;
}

// Collects the times so that the ratios can be printed as one table at the end.
class TableReporter : public benchmark::ConsoleReporter
{
public:
  void ReportRuns(const std::vector<Run>& runs) override
  {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
    {
      if (r.run_type != Run::RT_Iteration || runFailed(r, 0))
        continue;
      const std::string name = runName(r, 0);
      time_[name] = r.GetAdjustedRealTime();  // in the run's own time unit
      const auto it = r.counters.find("sim_s_per_wall_s");
      if (it != r.counters.end())
        rate_[name] = it->second.value;
    }
  }

  void printTable() const
  {
    std::printf(
        "\n| system | closed form (ns) | engine, particle kinematics (ns) | ratio | engine, Lagrangian Hessian (ns) "
        "| ratio | compiled symbolic equations (ns) | ratio | system file's model (ns) | ratio "
        "| the same by GiNaC's evalf (ns) | CVODE Adams, 1 kHz output (simulated s / wall s) "
        "| symbolic derivation (ms) | the built-in node's model (ns) | ratio |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
    {
      const std::string s(system);
      const double closed = get(time_, "closed_form/" + s);
      const double fast = get(time_, "engine_particle/" + s);
      const double hess = get(time_, "engine_hessian/" + s);
      const double compiled = get(time_, "compiled/" + s);
      const double file = get(time_, "file/" + s);
      const double builtin = get(time_, "builtin/" + s);
      std::printf(
          "| %s | %.1f | %.1f | %.2f | %.1f | %.2f | %.1f | %.2f | %.1f | %.2f | %.0f | %.0f | %.1f | %.1f | %.2f |\n",
          system, closed, fast, fast / closed, hess, hess / closed, compiled, compiled / closed, file, file / closed,
          get(time_, "ginac/" + s), get(rate_, "cvode_adams/" + s), get(time_, "symbolic/" + s),  // ms, its unit
          builtin, builtin / closed);
    }
    std::printf("\nA system file's start-up (read, validate, derive, compile), ms:");
    for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine", "double_pendulum"})
      std::printf(" %s %.1f;", system, get(time_, std::string("file_startup/") + system));
    std::printf("\nA built-in system's start-up (both formulations derived and compiled), ms:");
    for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
      std::printf(" %s %.1f;", system, get(time_, std::string("builtin_startup/") + system));
    std::printf("\n");
  }

  void printIntegrators() const
  {
    std::printf(
        "\n| system | CVODE Adams, minimal | IDA, constrained | variational, order 2 | order 4 | order 6 "
        "| variational, constrained (RATTLE) |\n"
        "|---|---|---|---|---|---|---|\n");
    for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
    {
      const std::string s(system);
      std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f |\n", system, get(rate_, "cvode_adams/" + s),
                  get(rate_, "ida_constrained/" + s), get(rate_, "variational2/" + s), get(rate_, "variational4/" + s),
                  get(rate_, "variational6/" + s), get(rate_, "variational2_constrained/" + s));
    }
    std::printf("\nIDA on the files with velocity constraints (simulated s / wall s):");
    for (const char* system : {"knife_edge", "rolling_disk"})
      std::printf(" %s %.0f;", system, get(rate_, std::string("ida_file/") + system));
    std::printf(
        "\n\n| one-sided example | with its events (simulated s / wall s) | without the constraints | ratio |\n"
        "|---|---|---|---|\n");
    for (const char* system : {"bouncing_ball", "hemisphere", "atwood_slack_rope"})
    {
      const double with = get(rate_, std::string("events/") + system),
                   without = get(rate_, std::string("no_events/") + system);
      std::printf("| %s | %.0f | %.0f | %.2f |\n", system, with, without, without > 0.0 ? with / without : 0.0);
    }
  }

private:
  static double get(const std::map<std::string, double>& m, const std::string& key)
  {
    const auto it = m.find(key);
    return it == m.end() ? 0.0 : it->second;
  }
  std::map<std::string, double> time_, rate_;
};

}  // namespace

int main(int argc, char** argv)
{
  benchmark::RegisterBenchmark("closed_form/cart_pendulum", closedFormCart);
  benchmark::RegisterBenchmark(
      "engine_particle/cart_pendulum", [](benchmark::State& s)
      { engineAcceleration<CartPendulum<>>(s, Derivation::kParticleKinematics, kCartSamples); });
  benchmark::RegisterBenchmark(
      "engine_hessian/cart_pendulum",
      [](benchmark::State& s) { engineAcceleration<CartPendulum<>>(s, Derivation::kLagrangianHessian, kCartSamples); });
  static const SymbolicEquations cart_eq = symbolicEquations<CartPendulum>("cart_pendulum");
  static const SymbolicEquations spring_eq = symbolicEquations<SpringPendulum>("spring_pendulum");
  static const SymbolicEquations atwood_eq = symbolicEquations<AtwoodMachine>("atwood_machine");
  static const ExpressionProgram cart = compileExpressions(cart_eq.outputs, cart_eq.inputs);
  static const ExpressionProgram spring = compileExpressions(spring_eq.outputs, spring_eq.inputs);
  static const ExpressionProgram atwood = compileExpressions(atwood_eq.outputs, atwood_eq.inputs);
  benchmark::RegisterBenchmark("compiled/cart_pendulum",
                               [](benchmark::State& s) { compiledAcceleration(s, cart, kCartSamples); });
  benchmark::RegisterBenchmark("ginac/cart_pendulum", [](benchmark::State& s)
                               { ginacAcceleration(s, cart_eq.outputs, cart_eq.inputs, kCartSamples); });
  static DefaultParameters defaults;
  static const auto cart_builtin = makeModel("cart_pendulum", defaults);
  static const auto spring_builtin = makeModel("spring_pendulum", defaults);
  static const auto atwood_builtin = makeModel("atwood_machine", defaults);
  benchmark::RegisterBenchmark("builtin/cart_pendulum",
                               [](benchmark::State& s) { modelAcceleration(s, *cart_builtin, kCartSamples); });
  benchmark::RegisterBenchmark("builtin/spring_pendulum",
                               [](benchmark::State& s) { modelAcceleration(s, *spring_builtin, kSpringSamples); });
  benchmark::RegisterBenchmark("builtin/atwood_machine",
                               [](benchmark::State& s) { modelAcceleration(s, *atwood_builtin, kAtwoodSamples); });
  // Each file read when its row runs (a filter that leaves it out needs no file), before the timed loop.
  benchmark::RegisterBenchmark("file/cart_pendulum",
                               [](benchmark::State& s)
                               {
                                 static const auto cart_file = fileModel("cart_pendulum");
                                 modelAcceleration(s, *cart_file, kCartSamples);
                               });
  benchmark::RegisterBenchmark("closed_form/spring_pendulum", closedFormSpring);
  benchmark::RegisterBenchmark("file/spring_pendulum",
                               [](benchmark::State& s)
                               {
                                 static const auto spring_file = fileModel("spring_pendulum");
                                 modelAcceleration(s, *spring_file, kSpringSamples);
                               });
  benchmark::RegisterBenchmark(
      "engine_particle/spring_pendulum", [](benchmark::State& s)
      { engineAcceleration<SpringPendulum<>>(s, Derivation::kParticleKinematics, kSpringSamples); });
  benchmark::RegisterBenchmark(
      "engine_hessian/spring_pendulum", [](benchmark::State& s)
      { engineAcceleration<SpringPendulum<>>(s, Derivation::kLagrangianHessian, kSpringSamples); });
  benchmark::RegisterBenchmark("compiled/spring_pendulum",
                               [](benchmark::State& s) { compiledAcceleration(s, spring, kSpringSamples); });
  benchmark::RegisterBenchmark("ginac/spring_pendulum", [](benchmark::State& s)
                               { ginacAcceleration(s, spring_eq.outputs, spring_eq.inputs, kSpringSamples); });
  benchmark::RegisterBenchmark("closed_form/atwood_machine", closedFormAtwood);
  benchmark::RegisterBenchmark("file/atwood_machine",
                               [](benchmark::State& s)
                               {
                                 static const auto atwood_file = fileModel("atwood_machine");
                                 modelAcceleration(s, *atwood_file, kAtwoodSamples);
                               });
  for (const char* name : {"cart_pendulum", "spring_pendulum", "atwood_machine", "double_pendulum"})
    benchmark::RegisterBenchmark((std::string("file_startup/") + name).c_str(),
                                 [name](benchmark::State& s) { fileStartup(s, name); })
        ->Unit(benchmark::kMillisecond);
  for (const char* name : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
    benchmark::RegisterBenchmark((std::string("builtin_startup/") + name).c_str(),
                                 [name](benchmark::State& s) { builtInStartup(s, name); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("compiled/atwood_machine",
                               [](benchmark::State& s) { compiledAcceleration(s, atwood, kAtwoodSamples); });
  benchmark::RegisterBenchmark("ginac/atwood_machine", [](benchmark::State& s)
                               { ginacAcceleration(s, atwood_eq.outputs, atwood_eq.inputs, kAtwoodSamples); });
  benchmark::RegisterBenchmark(
      "engine_particle/atwood_machine", [](benchmark::State& s)
      { engineAcceleration<AtwoodMachine<>>(s, Derivation::kParticleKinematics, kAtwoodSamples); });
  benchmark::RegisterBenchmark(
      "engine_hessian/atwood_machine", [](benchmark::State& s)
      { engineAcceleration<AtwoodMachine<>>(s, Derivation::kLagrangianHessian, kAtwoodSamples); });
  benchmark::RegisterBenchmark("cvode_adams/cart_pendulum",
                               [](benchmark::State& s) {
                                 cvodeThroughput<CartPendulum<>>(s, makeState({0.0, 2.5}, {0.3, 4.0}));
                               })
      ->Unit(benchmark::kMillisecond);
  // The same integrations through the dual-number oracle (the built-in nodes' route before the one evaluator).
  benchmark::RegisterBenchmark("cvode_adams_oracle/cart_pendulum",
                               [](benchmark::State& s)
                               {
                                 cvodeThroughput(s,
                                                 std::make_shared<LagrangianEngine<CartPendulum<>>>(CartPendulum<>()),
                                                 makeState({0.0, 2.5}, {0.3, 4.0}));
                               })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("cvode_adams_oracle/spring_pendulum",
                               [](benchmark::State& s)
                               {
                                 cvodeThroughput(
                                     s, std::make_shared<LagrangianEngine<SpringPendulum<>>>(SpringPendulum<>()),
                                     makeState({0.8, 0.9}, {0.0, 1.0}));
                               })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("cvode_adams/spring_pendulum",
                               [](benchmark::State& s) {
                                 cvodeThroughput<SpringPendulum<>>(s, makeState({0.8, 0.9}, {0.0, 1.0}));
                               })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("cvode_adams/atwood_machine",
                               [](benchmark::State& s)
                               {
                                 AtwoodMachine<> long_rope;
                                 long_rope.rope_length = 1e4;  // mass 1 falls about 180 m in the 20 s
                                 cvodeThroughput<AtwoodMachine<>>(s, makeState({0.5}, {0.0}), long_rope);
                               })
      ->Unit(benchmark::kMillisecond);

  for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
    benchmark::RegisterBenchmark((std::string("node_alone/") + system).c_str(),
                                 [system](benchmark::State& s)
                                 {
                                   DefaultParameters defaults;
                                   nodeAlone(s, makeFormulations(system, defaults));
                                 })
        ->Unit(benchmark::kMillisecond);
  // lagrangian_node's Simulation on a system file and on a robot's URDF (node_bench.py's fast-mode rows), each read
  // when its row runs.
  for (const char* file : {"system_files/double_pendulum.yaml", "urdf/seven_joint_arm.urdf"})
    benchmark::RegisterBenchmark(
        (std::string("node_alone/") + file).c_str(), [file](benchmark::State& s)
        { nodeAlone(s, compileSystemFormulations(readSystemFile(std::string("package://lagrangian_sim/") + file))); })
        ->Unit(benchmark::kMillisecond);

  otherIntegrators<CartPendulum<>>("cart_pendulum", makeState({0.0, 2.5}, {0.3, 4.0}));
  otherIntegrators<SpringPendulum<>>("spring_pendulum", makeState({0.8, 0.9}, {0.0, 1.0}));
  {
    AtwoodMachine<> long_rope;
    long_rope.rope_length = 1e4;
    otherIntegrators<AtwoodMachine<>>("atwood_machine", makeState({0.5}, {0.0}), long_rope);
  }

  // IDA on the system files with velocity constraints (the knife edge, the rolling disk), from each file's initial
  // state; the holonomic constraints' DAE is ida_constrained's above.
  for (const char* name : {"knife_edge", "rolling_disk"})
    benchmark::RegisterBenchmark(
        (std::string("ida_file/") + name).c_str(),
        [=](benchmark::State& s)
        {
          const SystemFile f = readSystemFile(std::string("package://lagrangian_sim/system_files/") + name + ".yaml");
          throughput(s, compileSystemFormulations(f), fileInitialState(f), Formulation::kMinimal, ida());
        })
        ->Unit(benchmark::kMillisecond);

  // Event location's cost: the files with one-sided constraints as shipped (their impacts, releases and contacts
  // located by CVODE's root finding, the contacts held), and the same files with the constraints taken out (free
  // flight over the same 20 s, no events), from each file's initial state; each file read when its row runs.
  for (const char* name : {"bouncing_ball", "hemisphere", "atwood_slack_rope"})
    for (const bool with_events : {true, false})
      benchmark::RegisterBenchmark(
          (std::string(with_events ? "events/" : "no_events/") + name).c_str(),
          [=](benchmark::State& s)
          {
            SystemFile f = readSystemFile(std::string("package://lagrangian_sim/system_files/") + name + ".yaml");
            if (!with_events)
            {
              f.derivation.unilateral_names.clear();
              f.derivation.unilateral_constraints.clear();
              f.derivation.restitutions.clear();
              f.unilateral_descriptions.clear();
            }
            throughput(s, compileSystemFormulations(f), fileInitialState(f));
          })
          ->Unit(benchmark::kMillisecond);

  benchmark::RegisterBenchmark("symbolic/cart_pendulum", symbolicDerivation<CartPendulum>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("symbolic/spring_pendulum", symbolicDerivation<SpringPendulum>)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("symbolic/atwood_machine", symbolicDerivation<AtwoodMachine>)
      ->Unit(benchmark::kMillisecond);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  TableReporter reporter;
  try
  {
    benchmark::RunSpecifiedBenchmarks(&reporter);
  }
  catch (const std::exception& e)  // a row's file not found, most often: say what to do in one line
  {
    std::fprintf(stderr,
                 "lagrangian_sim_bench: %s (source the workspace first: source devel/setup.bash, or set "
                 "ROS_PACKAGE_PATH to the package's folder)\n",
                 e.what());
    return 1;
  }
  reporter.printTable();
  reporter.printIntegrators();
#if LAGRANGIAN_SIM_BENCHMARK_HAS_SHUTDOWN
  benchmark::Shutdown();
#endif
  return 0;
}
