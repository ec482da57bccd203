// What every built-in system must satisfy: typed tests over the registry's own list (BuiltInSystems), so that a
// system added to the registry runs all of them. Each system's data for them (states, a force schedule, gauge
// functions) is its Expectations<System> entry below; a registered system without one does not compile.
//   energy      |E(t) - E0| <= 1e-8 max(|E0|, 1 J) over 100 s with no input, sampled at 100 Hz
//   work        E(t) - E0 = W, the work of the applied forces (integrated as W' = Q . q'), to 1e-8 J under a
//               piecewise-constant force schedule
//   gauge       L + dG/dt changes L and the momenta, not q'' (1e-12 relative) nor the motion (1e-10 over 10 s, RK4
//               at 1 ms for both runs, so that only the equations differ) (notes, non-uniqueness; docs/errata.md
//               item 8)
//   oracle      the compiled model (the product's one evaluator) and the dual-number engine of test/oracle/, in both
//               its derivations (particle kinematics, the Hessian of L), give the same motion (1e-10 over 10 s) and
//               the same momentum terms and Jacobians (1e-12 relative)
//   parameters  every value outside a parameter's domain is refused, naming it; the edge of the domain is accepted;
//               a default-constructed system holds its table's defaults
//   frames      every frame at a particle sits at r_i(q), to 1e-12 relative, for random parameters and states; no
//               frame tilts out of the plane
//   URDF        joints named as the coordinates, links prefixed, the root frame as given
// Closed-form checks live in test_engine_closed_form.cpp and test_exact_solutions.cpp, where a system has one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "oracle/gauge_term.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "oracle/lagrangian_engine.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/presentation/urdf_writer.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::expectInvalid;
using lagrangian_sim::testing::makeState;
using lagrangian_sim::testing::maxDeviation;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::runFixedStep;
using lagrangian_sim::testing::totalEnergy;
using lagrangian_sim::testing::uniform;

namespace
{
Input applied(std::initializer_list<double> u, std::initializer_list<double> q = {})
{
  return Input{lagrangian_sim::testing::vector(u), lagrangian_sim::testing::vector(q)};
}

// Several gauge functions G(q): polynomial, trigonometric, mixed. Each adds dG/dt = (dG/dq) q' to L.
struct PolynomialGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    return 3.0 * q[0] * q[0] * q[1] - q[1] * q[1] * q[1] + 0.5 * q[0];
  }
};
struct TrigonometricGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    using std::cos;
    using std::sin;
    return 2.0 * sin(q[1]) * cos(q[1]) + cos(3.0 * q[1]);
  }
};
struct MixedGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    using std::exp;
    using std::sin;
    return q[0] * sin(q[1]) + exp(0.1 * q[0]) * q[1] * q[1];
  }
};
struct AtwoodGauge
{
  template <class S>
  S operator()(const std::array<S, 1>& q) const
  {
    using std::sin;
    return q[0] * q[0] * q[0] + sin(q[0]);
  }
};

// ---- each system's test data -------------------------------------------------------------------------------------
template <class System>
struct Expectations;

template <>
struct Expectations<CartPendulum<>>
{
  // A large swing through the inverted position and back: theta from 2.5 rad with a push.
  static CartPendulum<> energySystem() { return {}; }
  static State energyState() { return makeState({0.0, 2.5}, {0.3, 4.0}); }
  static CartPendulum<> workSystem() { return {}; }
  static State workState() { return makeState({0.0, 3.0}, {0.0, 0.0}); }
  static std::vector<Input> workSchedule()
  {
    return {applied({2.0}), applied({-3.5}), applied({0.0}), applied({1.0}, {0.0, 0.05})};
  }
  static constexpr double kWorkSegment = 2.5;
  static CartPendulum<> motionSystem() { return {}; }
  static State gaugeState() { return makeState({0.1, 2.8}, {0.5, 1.0}); }
  static Input gaugeInput() { return applied({0.8}, {0.0, 0.0}); }
  using Gauges = std::tuple<PolynomialGauge, TrigonometricGauge, MixedGauge>;
  static State derivationState() { return makeState({0.0, 2.9}, {0.0, 0.5}); }
  static Input derivationInput() { return applied({0.3}, {0.0, 0.0}); }
};

template <>
struct Expectations<SpringPendulum<>>
{
  static SpringPendulum<> energySystem() { return {}; }
  static State energyState() { return makeState({0.8, 0.9}, {0.0, 1.0}); }
  static SpringPendulum<> workSystem() { return {}; }
  static State workState() { return makeState({0.7, 0.2}, {0.0, 0.0}); }
  static std::vector<Input> workSchedule()
  {
    return {applied({1.5, 0.0}), applied({-0.5, 2.0}), applied({0.0, 0.0}, {0.3, -0.1})};
  }
  static constexpr double kWorkSegment = 3.0;
  static SpringPendulum<> motionSystem() { return {}; }
  static State gaugeState() { return makeState({1.1, 0.5}, {0.1, -0.7}); }
  static Input gaugeInput() { return applied({0.1, 0.3}, {0.0, 0.0}); }
  using Gauges = std::tuple<PolynomialGauge, MixedGauge>;
  static State derivationState() { return gaugeState(); }
  static Input derivationInput() { return gaugeInput(); }
};

template <>
struct Expectations<AtwoodMachine<>>
{
  static AtwoodMachine<> withRope(double length)
  {
    AtwoodMachine<> p;
    p.rope_length = length;
    return p;
  }
  // Mass 1 falls about 4.5 km in 100 s with the default masses (a = 0.89 m/s^2).
  static AtwoodMachine<> energySystem() { return withRope(1e4); }
  static State energyState() { return makeState({1.0}, {0.0}); }
  static AtwoodMachine<> workSystem() { return withRope(100.0); }
  static State workState() { return makeState({50.0}, {0.0}); }
  static std::vector<Input> workSchedule() { return {applied({-5.0}), applied({3.0}), applied({0.0}, {-1.0})}; }
  static constexpr double kWorkSegment = 2.0;
  static AtwoodMachine<> motionSystem() { return withRope(100.0); }
  static State gaugeState() { return makeState({1.0}, {0.2}); }
  static Input gaugeInput() { return applied({0.5}, {0.0}); }
  using Gauges = std::tuple<AtwoodGauge>;
  static State derivationState() { return gaugeState(); }
  static Input derivationInput() { return gaugeInput(); }
};

// ---- the typed suite over the registry ---------------------------------------------------------------------------
template <class List>
struct GTestTypes;
template <class... Tags>
struct GTestTypes<SystemList<Tags...>>
{
  using type = ::testing::Types<typename Tags::template Type<double>...>;
};

template <class System>
class Conformance : public ::testing::Test
{
protected:
  using Data = Expectations<System>;
};
// Results read Conformance/cart_pendulum.EnergyIsConservedWithoutInputs.
struct SystemName
{
  template <class System>
  static std::string GetName(int /*index*/)
  {
    return System::kName;
  }
};
TYPED_TEST_SUITE(Conformance, GTestTypes<BuiltInSystems>::type, SystemName);

constexpr double kTrajectoryTol = 1e-10;

TYPED_TEST(Conformance, EnergyIsConservedWithoutInputs)
{
  using Data = typename TestFixture::Data;
  const auto model = compileBuiltIn(Data::energySystem());
  Simulation sim(model, IntegratorOptions{}, Data::energyState());
  const double e0 = totalEnergy(sim);
  const double tol = 1e-8 * std::max(std::abs(e0), 1.0);
  double worst = 0.0;
  for (int i = 1; i <= 10000; ++i)
  {
    sim.advanceTo(0.01 * i);
    worst = std::max(worst, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(worst, tol) << TypeParam::kName << ": E0 = " << e0 << " J";
  // The work of the (absent) applied forces stays zero.
  EXPECT_EQ(sim.inputWork(), 0.0);
}

TYPED_TEST(Conformance, EnergyChangesByTheWorkOfTheAppliedForces)
{
  using Data = typename TestFixture::Data;
  const auto model = compileBuiltIn(Data::workSystem());
  Simulation sim(model, IntegratorOptions{}, Data::workState());
  const double e0 = totalEnergy(sim);
  double t = 0.0;
  double worst = 0.0;
  for (const Input& input : Data::workSchedule())
  {
    sim.setInput(input);
    for (int i = 1; i <= 100; ++i)
    {
      sim.advanceTo(t + Data::kWorkSegment * i / 100.0);
      worst = std::max(worst, std::abs(totalEnergy(sim) - e0 - sim.inputWork()));
    }
    t += Data::kWorkSegment;
  }
  EXPECT_GT(std::abs(sim.inputWork()), 0.1) << "the schedule must do real work";
  EXPECT_LE(worst, 1e-8) << TypeParam::kName;
}

// G(q) as text over the coordinates' names: the functor evaluated on GiNaC symbols.
template <class System, class G>
std::string gaugeText(G gauge)
{
  std::array<GiNaC::ex, System::kDof> q;
  for (int j = 0; j < System::kDof; ++j)
    q[j] = detail::makeSymbol(System::coordinates()[j].name);
  return toText(gauge(q));
}

template <class System, class G>
void expectGaugeInvariance(const System& system, G gauge, const State& initial, const Input& input)
{
  const auto plain = compileBuiltIn(system);
  const auto gauged = compileBuiltIn(system, gaugeText<System>(gauge));
  // The same through the dual-number oracle, with G as C++.
  const auto oracle = std::make_shared<LagrangianEngine<WithGaugeTerm<System, G>>>(withGaugeTerm(system, gauge));
  EXPECT_NEAR(oracle->dynamics(initial, 0.0, input).lagrangian, gauged->dynamics(initial, 0.0, input).lagrangian,
              1e-12 * (1.0 + std::abs(oracle->dynamics(initial, 0.0, input).lagrangian)));
  // L changes by dG/dt ...
  const Dynamics a = plain->dynamics(initial, 0.0, input);
  const Dynamics b = gauged->dynamics(initial, 0.0, input);
  EXPECT_GT(std::abs(b.lagrangian - a.lagrangian), 1e-3) << "the gauge term must change L";
  // ... the momenta change by dG/dq ...
  const auto pa = plain->lagrangianPartials(initial.position, initial.velocity, 0.0);
  const auto pb = gauged->lagrangianPartials(initial.position, initial.velocity, 0.0);
  EXPECT_GT((pb.dL_dqd - pa.dL_dqd).norm(), 1e-3);
  // ... and the equations do not: same q'' at random states, same trajectory.
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100; ++i)
  {
    State s = initial;
    for (int j = 0; j < s.position.size(); ++j)
    {
      s.position[j] += uniform(rng, -0.5, 0.5);
      s.velocity[j] += uniform(rng, -2.0, 2.0);
    }
    EXPECT_LE(relativeError(gauged->dynamics(s, 0.0, input).acceleration, plain->dynamics(s, 0.0, input).acceleration),
              1e-12);
  }
  EXPECT_LE(maxDeviation(runFixedStep(plain, initial, input), runFixedStep(gauged, initial, input)), kTrajectoryTol);
}

TYPED_TEST(Conformance, GaugeTermLeavesTheEquationsUnchanged)
{
  using Data = typename TestFixture::Data;
  std::apply([](auto... gauge)
             { (expectGaugeInvariance(Data::motionSystem(), gauge, Data::gaugeState(), Data::gaugeInput()), ...); },
             typename Data::Gauges{});
}

// The compiled model (symbolic derivation, compiled programs) and the dual-number oracle in both its derivations
// (particle kinematics, the Hessian of L): the same motion.
TYPED_TEST(Conformance, TheCompiledModelAndTheDualNumberOracleGiveTheSameTrajectory)
{
  using Data = typename TestFixture::Data;
  const TypeParam p = Data::motionSystem();
  const State s = Data::derivationState();
  const Input u = Data::derivationInput();
  const auto compiled = runFixedStep(compileBuiltIn(p), s, u);
  for (Derivation derivation : {Derivation::kParticleKinematics, Derivation::kLagrangianHessian})
    EXPECT_LE(maxDeviation(compiled, runFixedStep(std::make_shared<LagrangianEngine<TypeParam>>(p, derivation), s, u)),
              kTrajectoryTol);
}

// The variational integrator's terms (p = dL/dq', dL/dq + Q, L and their Jacobians along (q, q')): the compiled
// model's equal the oracle's in both its derivations, to rounding.
TYPED_TEST(Conformance, TheCompiledModelAndTheDualNumberOracleGiveTheSameMomentumTerms)
{
  using Data = typename TestFixture::Data;
  const TypeParam p = Data::motionSystem();
  const State s = Data::derivationState();
  const Input u = Data::derivationInput();
  const auto compiled = compileBuiltIn(p);
  const Eigen::VectorXd q_direct =
      u.generalized.size() ? u.generalized : Eigen::VectorXd::Zero(compiled->coordinateCount());
  for (auto [with_derivatives, derivation] :
       {std::make_pair(false, Derivation::kParticleKinematics), std::make_pair(true, Derivation::kParticleKinematics),
        std::make_pair(false, Derivation::kLagrangianHessian), std::make_pair(true, Derivation::kLagrangianHessian)})
  {
    const LagrangianEngine<TypeParam> oracle(p, derivation);
    MomentumTerms a, b;
    compiled->momentumTerms(s.position.data(), s.velocity.data(), 0.3, u.applied.data(), q_direct.data(),
                            with_derivatives, a);
    oracle.momentumTerms(s.position.data(), s.velocity.data(), 0.3, u.applied.data(), q_direct.data(), with_derivatives,
                         b);
    const auto close = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y)
    { return (x - y).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + y.lpNorm<Eigen::Infinity>()); };
    EXPECT_TRUE(close(a.momentum, b.momentum)) << a.momentum.transpose() << " vs " << b.momentum.transpose();
    EXPECT_TRUE(close(a.force, b.force)) << a.force.transpose() << " vs " << b.force.transpose();
    EXPECT_TRUE(close(a.generalized_force, b.generalized_force));
    EXPECT_NEAR(a.lagrangian, b.lagrangian, 1e-12 * (1.0 + std::abs(b.lagrangian)));
    if (with_derivatives)
    {
      EXPECT_TRUE(close(a.momentum_jacobian, b.momentum_jacobian)) << a.momentum_jacobian << "\nvs\n"
                                                                   << b.momentum_jacobian;
      EXPECT_TRUE(close(a.force_jacobian, b.force_jacobian)) << a.force_jacobian << "\nvs\n" << b.force_jacobian;
    }
  }
}

TYPED_TEST(Conformance, EveryBadParameterIsRefusedByName)
{
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& spec : TypeParam::parameters())
  {
    std::vector<double> bad = {nan, inf, -inf, -1.0};
    if (spec.domain == ParameterDomain::kPositive)
      bad.push_back(0.0);
    for (double value : bad)
    {
      TypeParam s;
      s.*(spec.member) = value;
      std::ostringstream shown;
      shown << value;
      expectInvalid([&] { compileBuiltIn(s); }, {spec.name, spec.symbol, shown.str()});
    }
    TypeParam ok;
    ok.*(spec.member) = spec.domain == ParameterDomain::kPositive ? 1e-3 : 0.0;
    EXPECT_NO_THROW(compileBuiltIn(ok)) << spec.name << " at the edge of its domain";
  }
}

TYPED_TEST(Conformance, DefaultsMatchTheTable)
{
  const TypeParam s;
  for (const auto& spec : TypeParam::parameters())
    EXPECT_EQ(s.*(spec.member), spec.default_value) << spec.name;
  // The description carries the table as data: symbol, unit, default, domain, description, value.
  const auto model = compileBuiltIn(s);
  const auto& described = model->description().parameters;
  ASSERT_EQ(described.size(), TypeParam::parameters().size());
  for (size_t i = 0; i < described.size(); ++i)
  {
    const auto& spec = TypeParam::parameters()[i];
    EXPECT_EQ(described[i].name, spec.name);
    EXPECT_EQ(described[i].symbol, spec.symbol);
    EXPECT_EQ(described[i].unit, spec.unit);
    EXPECT_EQ(described[i].default_value, spec.default_value);
    EXPECT_EQ(described[i].domain, spec.domain);
    EXPECT_EQ(described[i].description, spec.description);
    EXPECT_EQ(described[i].value, spec.default_value);
  }
  EXPECT_EQ(model->description().title, TypeParam::kTitle);
}

TYPED_TEST(Conformance, FrameOriginsAreTheParticlePositions)
{
  constexpr int kSamples = 1000;
  constexpr double kRelTol = 1e-12;
  std::mt19937_64 rng(5);
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i < kSamples; ++i)
  {
    // Every physical parameter drawn from [0.1, 5] in its SI unit.
    TypeParam system;
    for (const auto& spec : TypeParam::parameters())
      system.*(spec.member) = uniform(rng, 0.1, 5.0);
    const auto compiled = compileBuiltIn(system);
    const Model& model = *compiled;
    const SystemDescription& d = model.description();
    Eigen::VectorXd q(model.coordinateCount());
    for (int j = 0; j < q.size(); ++j)
      q[j] = uniform(rng, -4.0, 4.0);
    const std::vector<int> parents =
        frameParents(d.name, d.frames, model.coordinateCount(), static_cast<int>(d.particles.size()));
    const auto frames = rootTransforms(d.frames, parents, q);
    const auto r = model.particlePositions(q);
    for (size_t f = 0; f < d.frames.size(); ++f)
    {
      if (d.frames[f].particle < 0)
        continue;
      const Vec2<double>& ri = r[static_cast<size_t>(d.frames[f].particle)];
      const Eigen::Vector3d expected(ri.x, 0.0, ri.y);  // the notes' e_y is world z
      const double err = (frames[f].translation() - expected).norm() / std::max(1.0, expected.norm());
      worst = std::max(worst, err);
      ++checked;
      ASSERT_LE(err, kRelTol) << TypeParam::kName << ": frame " << d.frames[f].name << " at q = " << q.transpose();
    }
  }
  EXPECT_GE(checked, kSamples) << TypeParam::kName << ": no frame at a particle";
  this->RecordProperty("worst", std::to_string(worst));
}

TYPED_TEST(Conformance, EveryFrameKeepsItsYAxisAlongWorldY)
{
  // The markers and the URDF's visuals lie in each frame's x-z plane; that is the system's plane only if no frame
  // tilts out of it.
  std::mt19937_64 rng(6);
  const auto compiled = compileBuiltIn(TypeParam());
  const Model& model = *compiled;
  const SystemDescription& d = model.description();
  const auto parents = frameParents(d.name, d.frames, model.coordinateCount(), static_cast<int>(d.particles.size()));
  for (int i = 0; i < 100; ++i)
  {
    Eigen::VectorXd q(model.coordinateCount());
    for (int j = 0; j < q.size(); ++j)
      q[j] = uniform(rng, -4.0, 4.0);
    for (const auto& t : rootTransforms(d.frames, parents, q))
    {
      EXPECT_NEAR(std::abs((t.linear() * Eigen::Vector3d::UnitY()).y()), 1.0, 1e-15) << TypeParam::kName;
      EXPECT_EQ(t.translation().y(), 0.0) << TypeParam::kName;
    }
  }
}

TYPED_TEST(Conformance, UrdfJointsAreNamedAsTheCoordinatesAndLinksCarryThePrefix)
{
  const auto compiled = compileBuiltIn(TypeParam());
  const Model& model = *compiled;
  const std::string urdf =
      robotDescription(model, builtInPresentation(TypeParam()), UrdfOptions{"map", "first", 1000.0});
  std::vector<std::string> joints;
  const std::regex joint("<joint name=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint); it != std::sregex_iterator(); ++it)
    joints.push_back((*it)[1]);
  ASSERT_FALSE(joints.empty()) << urdf;
  for (const CoordinateInfo& c : model.description().coordinates)
    EXPECT_EQ(std::count(joints.begin(), joints.end(), c.name), 1) << "joint " << c.name << "\n" << urdf;
  for (const FrameInfo& f : model.description().frames)
    EXPECT_NE(urdf.find("<link name=\"first/" + f.name + "\""), std::string::npos) << f.name;
  EXPECT_NE(urdf.find("<link name=\"map\">"), std::string::npos);
  EXPECT_EQ(urdf.find("first/" + joints.front()), std::string::npos) << "joint names are not prefixed";
}

}  // namespace
