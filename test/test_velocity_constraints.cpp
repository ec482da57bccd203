// Velocity (non-holonomic) constraints in system files (`velocity_constraints:`, the notes' K_S): the examples in
// system_files/ against closed forms written out here (the knife edge on an incline, the vertical rolling disk, the
// Chaplygin sleigh), the multipliers against the forces those closed forms need, the constraints held along the
// motion, the refusals where a velocity constraint has no meaning (the ODE and variational integrators, linearize,
// find_equilibrium, stationary paths), and the integrable (holonomic in disguise) and bad ones refused by name.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/equilibrium.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/analyses/stationary_path.h"
#include "lagrangian_sim/integrators/constrained_dynamics.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "test_support.h"
#include "velocity_constraint_references.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string file(const char* name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name;
}

State fileState(const SystemFile& f)
{
  const auto n = static_cast<Eigen::Index>(f.initial_position.size());
  return State{Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), n),
               Eigen::Map<const Eigen::VectorXd>(f.initial_velocity.data(), n)};
}

IntegratorOptions ida()
{
  IntegratorOptions o;
  o.type = IntegratorType::kIda;
  return o;
}

// The largest |A q' + a0| the constraint forces report.
double constraintResidual(const ConstrainedAcceleration& c)
{
  return c.velocity_residuals.size() ? c.velocity_residuals.lpNorm<Eigen::Infinity>() : 0.0;
}

// The skate against KnifeEdgeReference's closed forms over 10 s (velocity_constraint_references.h).
TEST(VelocityConstraints, TheKnifeEdgeDriftsAcrossTheIncline)
{
  const KnifeEdgeReference reference;
  const SystemFile f = readSystemFile(file("knife_edge.yaml"));
  const SymbolicDerivation& d = f.derivation;
  // The notes' count: N = 0 particles, B = 1 body, K_H = 0, K_S = 1: M = 2N + 3B - K_H - K_S = 2 velocities free,
  // while the configuration (x, y, theta) keeps all 3.
  EXPECT_EQ(d.particles, 0);
  EXPECT_EQ(d.bodies(), 1);
  EXPECT_EQ(d.holonomic_constraints, 0);
  EXPECT_EQ(d.nonholonomic_constraints, 1);
  const EquationText text = d.text();
  EXPECT_EQ(text.degrees_of_freedom - static_cast<int>(text.velocity_constraint_names.size()), 2);
  ASSERT_EQ(text.velocity_constraints.size(), 1u);
  const auto model = compileSystemModel(f);
  ASSERT_EQ(model->velocityConstraintCount(), 1);
  EXPECT_EQ(model->constraintCount(), 0);

  Simulation sim(model, ida(), fileState(f));
  const double e0 = totalEnergy(sim);
  double position = 0.0, force = 0.0, residual = 0.0, energy = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    const double t = 0.01 * i;
    sim.advanceTo(t);
    position = std::max(position, (sim.state().position - reference.position(t)).lpNorm<Eigen::Infinity>());
    const ConstrainedAcceleration c = sim.constraintForces();
    ASSERT_EQ(c.forces.size(), 1);
    force = std::max(force, std::abs(c.forces[0] - reference.lateralForce(t)));
    residual = std::max(residual, constraintResidual(c));
    energy = std::max(energy, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(position, 1e-9);
  EXPECT_LE(force, 1e-8);
  EXPECT_LE(residual, 1e-10);
  // IDA's energy error over 10 s at its 1e-12 tolerances: measured 1.3e-9 J (5.5e-10 J while the compiled programs
  // folded their constants in floating point, in an order that varied from process to process).
  EXPECT_LE(energy, 3e-9);
  // It drifts across the slope at the mean speed g sin(alpha) / (2 w), not down it.
  EXPECT_NEAR(sim.state().position[1] / 10.0, reference.slope() / (2 * reference.w), 0.05);
}

// The knife edge's q'' from the KKT system at random states and inputs against the equations written in the blade's
// axes: v' = g sin(alpha) cos(theta) + push / m along the heading, theta'' = tau / I, and the centripetal v theta'
// across it.
TEST(VelocityConstraints, TheKnifeEdgesAccelerationIsTheBladesEquations)
{
  const double m = 1.0, I = 0.01, gs = 9.81 * std::sin(0.3);
  const auto model = compileSystemModel(readSystemFile(file("knife_edge.yaml")));
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double th = uniform(rng, -4, 4), v = uniform(rng, -3, 3), w = uniform(rng, -3, 3);
    const double tau = uniform(rng, -2, 2), push = uniform(rng, -2, 2);
    const State s{vector({uniform(rng, -5, 5), uniform(rng, -5, 5), th}),
                  vector({v * std::cos(th), v * std::sin(th), w})};
    const ConstrainedAcceleration c = constrainedDynamics(*model, 0.0, s, Input{vector({tau, push}), {}});
    const double dv = gs * std::cos(th) + push / m;
    const Eigen::VectorXd expected =
        vector({dv * std::cos(th) - v * w * std::sin(th), dv * std::sin(th) + v * w * std::cos(th), tau / I});
    worst = std::max(
        worst, (c.acceleration - expected).lpNorm<Eigen::Infinity>() / (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
}

// The disk against RollingDiskReference's circle over 10 s (velocity_constraint_references.h).
TEST(VelocityConstraints, TheRollingDiskRunsRoundItsCircle)
{
  const RollingDiskReference reference;
  const double rho = reference.radius();
  const SystemFile f = readSystemFile(file("rolling_disk.yaml"));
  EXPECT_EQ(f.derivation.nonholonomic_constraints, 2);
  const auto model = compileSystemModel(f);
  ASSERT_EQ(model->velocityConstraintCount(), 2);
  // At the default 1e-12 the energy moves by 1e-9 J over these 10 s (the spin phi' by 1.5e-9 rad/s): 1e-10 J takes
  // ten times tighter tolerances.
  IntegratorOptions o = ida();
  o.rel_tol = o.abs_tol = 1e-13;
  Simulation sim(model, o, fileState(f));
  const double e0 = totalEnergy(sim);
  double position = 0.0, rates = 0.0, force = 0.0, residual = 0.0, energy = 0.0, radius = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    const double t = 0.01 * i;
    sim.advanceTo(t);
    const State s = sim.state();
    position = std::max(position, (s.position - reference.position(t)).lpNorm<Eigen::Infinity>());
    rates = std::max({rates, std::abs(s.velocity[2] - reference.turn), std::abs(s.velocity[3] - reference.spin)});
    radius = std::max(radius, std::abs(std::hypot(s.position[0], s.position[1] - rho) - rho));
    const ConstrainedAcceleration c = sim.constraintForces();
    ASSERT_EQ(c.forces.size(), 2);
    force = std::max(force, (c.forces - reference.friction(t)).lpNorm<Eigen::Infinity>());
    residual = std::max(residual, constraintResidual(c));
    energy = std::max(energy, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(position, 1e-9);
  EXPECT_LE(rates, 1e-10);
  EXPECT_LE(radius, 1e-9);
  EXPECT_LE(force, 1e-8);
  EXPECT_LE(residual, 1e-10);
  EXPECT_LE(energy, 1e-10);
}

// The sleigh (m = 1 kg, I = 0.05 kg m^2, a = 0.2 m) from u0 = 0.5 m/s, w0 = 2 rad/s. With J = I + m a^2, the
// energy E = m u^2 / 2 + J w^2 / 2 is conserved, u' = a w^2 = (m a / J)(U^2 - u^2) with U^2 = 2 E / m, so
// u = U tanh(k t + s0) (k = m a U / J, s0 = atanh(u0 / U)), w = w0 cosh(s0) / cosh(k t + s0), and the heading
// theta = w0 cosh(s0) (gd(k t + s0) - gd(s0)) / k (gd the Gudermannian, atan(sinh)): the sleigh ends on a straight
// line at the speed U and the heading theta_inf = w0 cosh(s0) (pi / 2 - gd(s0)) / k.
TEST(VelocityConstraints, TheChaplyginSleighEndsOnAStraightLine)
{
  const double m = 1.0, I = 0.05, a = 0.2, u0 = 0.5, w0 = 2.0, J = I + m * a * a;
  const double U = std::sqrt(u0 * u0 + J * w0 * w0 / m), k = m * a * U / J, s0 = std::atanh(u0 / U);
  const auto gd = [](double x) { return std::atan(std::sinh(x)); };
  const SystemFile f = readSystemFile(file("chaplygin_sleigh.yaml"));
  const auto model = compileSystemModel(f);
  ASSERT_EQ(model->velocityConstraintCount(), 1);
  Simulation sim(model, ida(), fileState(f));
  const double e0 = totalEnergy(sim);
  EXPECT_NEAR(e0, m * u0 * u0 / 2 + J * w0 * w0 / 2, 1e-15);
  double motion = 0.0, residual = 0.0, energy = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    const double t = 0.01 * i;
    sim.advanceTo(t);
    const State s = sim.state();
    const double th = s.position[2];
    const double u = s.velocity[0] * std::cos(th) + s.velocity[1] * std::sin(th);
    motion = std::max({motion, std::abs(u - U * std::tanh(k * t + s0)),
                       std::abs(s.velocity[2] - w0 * std::cosh(s0) / std::cosh(k * t + s0)),
                       std::abs(th - w0 * std::cosh(s0) * (gd(k * t + s0) - gd(s0)) / k)});
    residual = std::max(residual, constraintResidual(sim.constraintForces()));
    energy = std::max(energy, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(motion, 1e-9);
  EXPECT_LE(residual, 1e-10);
  EXPECT_LE(energy, 1e-10);
  // By t = 10 s (k t = 17) the turning has died out: a straight line at the speed U and the heading theta_inf.
  EXPECT_LE(std::abs(sim.state().velocity[2]), 1e-6);
  EXPECT_NEAR(sim.state().velocity.head(2).norm(), U, 1e-9);
  EXPECT_NEAR(sim.state().position[2], w0 * std::cosh(s0) * (M_PI / 2 - gd(s0)) / k, 1e-6);
}

// The sleigh's q'' from the KKT system at random states against its equations in the body's axes: u' = a w^2,
// J w' = -m a u w, the centre's acceleration (u w + a w') across the heading and none along it.
TEST(VelocityConstraints, TheSleighsAccelerationIsChaplyginsEquations)
{
  const double m = 1.0, I = 0.05, a = 0.2, J = I + m * a * a;
  const auto model = compileSystemModel(readSystemFile(file("chaplygin_sleigh.yaml")));
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double th = uniform(rng, -4, 4), u = uniform(rng, -3, 3), w = uniform(rng, -3, 3);
    // The centre's velocity u e + a w e_perp: the blade's point P moves along the heading only.
    const State s{vector({uniform(rng, -5, 5), uniform(rng, -5, 5), th}),
                  vector({u * std::cos(th) - a * w * std::sin(th), u * std::sin(th) + a * w * std::cos(th), w})};
    const ConstrainedAcceleration c = constrainedDynamics(*model, 0.0, s, model->zeroInput());
    const double dw = -m * a * u * w / J, across = u * w + a * dw;
    const Eigen::VectorXd expected = vector({-across * std::sin(th), across * std::cos(th), dw});
    worst = std::max(
        worst, (c.acceleration - expected).lpNorm<Eigen::Infinity>() / (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
}

// Hamilton's principle needs independent variations of every coordinate, which velocity constraints take away: the
// variational integrator and stationary paths refuse such a system, as do the ODE integrators (no multipliers),
// linearize and find_equilibrium (q''(q, q', u) without the constraints' forces), each saying why.
TEST(VelocityConstraints, RefusedWhereTheyDoNotApply)
{
  const SystemFile f = readSystemFile(file("knife_edge.yaml"));
  const auto model = compileSystemModel(f);
  for (IntegratorType type :
       {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kRk4, IntegratorType::kVariational})
  {
    IntegratorOptions o;
    o.type = type;
    expectInvalid([&] { Simulation(model, o, fileState(f)); },
                  {"knife_edge", "1 velocity constraints", "only 'ida'", "Hamilton's principle"});
  }
  expectInvalid([&] { linearize(*model, 0.0, fileState(f), model->zeroInput()); },
                {"knife_edge keeps 1 velocity constraint(s)", "linearisation"});
  expectInvalid([&] { findEquilibrium(*model, fileState(f).position, model->zeroInput(), {}); },
                {"knife_edge keeps 1 velocity constraint(s)"});
  expectInvalid(
      [&] {
        findStationaryPath(*model, vector({0, 0, 0}), vector({1, 0, 0}), 1.0, {}, {});
      },
      {"knife_edge keeps 1 velocity constraint(s)", "Hamilton's principle", "Lagrange-d'Alembert"});
}

// The constraint programs' derivatives, which the DAE's Newton Jacobian and the KKT solve are assembled from, against
// central differences of the values they derive (step 1e-5, 1e-7 relative) at random states, for the holonomic
// constraints of the ladder (G = df/dq, the Hessians d2f_k/dq2, G'q' = q'^T H_k q') and the velocity constraints of
// the knife edge, the rolling disk and the sleigh (A = dc/dq', dc/dq, dA/dq, gamma = (dc/dq) q' + dc/dt). A wrong
// Jacobian entry would cost Newton iterations rather than accuracy, and so would pass the closed-form tests.
TEST(VelocityConstraints, TheConstraintProgramsDerivativesAreTheirDifferences)
{
  constexpr double h = 1e-5;
  std::mt19937_64 rng(5);
  for (const char* name : {"ladder.yaml", "knife_edge.yaml", "rolling_disk.yaml", "chaplygin_sleigh.yaml"})
  {
    SCOPED_TRACE(name);
    const auto model = compileSystemModel(readSystemFile(file(name)));
    const auto workspace = model->makeWorkspace();
    const int n = model->coordinateCount(), m = model->constraintCount(), s = model->velocityConstraintCount();
    ASSERT_GT(m + s, 0);
    double worst = 0.0;
    const auto compare = [&](const Eigen::MatrixXd& value, const Eigen::MatrixXd& difference)
    { worst = std::max(worst, (value - difference).cwiseAbs().maxCoeff() / (1.0 + difference.cwiseAbs().maxCoeff())); };
    for (int trial = 0; trial < 50; ++trial)
    {
      Eigen::VectorXd q(n), qd(n);
      for (int j = 0; j < n; ++j)
      {
        q[j] = uniform(rng, -1.5, 1.5);
        qd[j] = uniform(rng, -2, 2);
      }
      const double t = uniform(rng, 0, 3);
      if (m > 0)
      {
        Eigen::VectorXd f(m), product(m);
        Eigen::MatrixXd g(m, n), hessians(n, n * m);
        model->constraints(*workspace, q.data(), qd.data(), f.data(), g.data(), product.data());
        model->constraintHessians(*workspace, q.data(), hessians.data());
        Eigen::MatrixXd dg(m, n);
        std::vector<Eigen::MatrixXd> dh(m, Eigen::MatrixXd(n, n));
        for (int i = 0; i < n; ++i)
        {
          Eigen::VectorXd up = q, down = q, f_up(m), f_down(m);
          up[i] += h;
          down[i] -= h;
          Eigen::MatrixXd g_up(m, n), g_down(m, n);
          model->constraints(*workspace, up.data(), nullptr, f_up.data(), g_up.data(), nullptr);
          model->constraints(*workspace, down.data(), nullptr, f_down.data(), g_down.data(), nullptr);
          dg.col(i) = (f_up - f_down) / (2 * h);
          for (int k = 0; k < m; ++k)
            dh[k].col(i) = (g_up.row(k) - g_down.row(k)).transpose() / (2 * h);
        }
        compare(g, dg);
        for (int k = 0; k < m; ++k)
        {
          const Eigen::MatrixXd hk = hessians.middleCols(k * n, n);
          compare(hk, dh[k]);
          compare(Eigen::MatrixXd::Constant(1, 1, product[k]), Eigen::MatrixXd::Constant(1, 1, qd.dot(hk * qd)));
        }
      }
      if (s > 0)
      {
        Eigen::VectorXd c(s), gamma(s);
        Eigen::MatrixXd a(s, n), dc(s, n), derivatives(n, n * s);
        model->velocityConstraints(*workspace, q.data(), qd.data(), t, c.data(), a.data(), gamma.data(), dc.data());
        model->velocityConstraintCoefficientDerivatives(*workspace, q.data(), t, derivatives.data());
        const auto at = [&](const Eigen::VectorXd& position, const Eigen::VectorXd& velocity, double time)
        {
          Eigen::VectorXd value(s);
          Eigen::MatrixXd coefficients(s, n);
          model->velocityConstraints(*workspace, position.data(), velocity.data(), time, value.data(),
                                     coefficients.data(), nullptr, nullptr);
          return std::make_pair(value, coefficients);
        };
        Eigen::MatrixXd da_dqd(s, n), dc_dq(s, n);
        std::vector<Eigen::MatrixXd> da_dq(s, Eigen::MatrixXd(n, n));
        for (int i = 0; i < n; ++i)
        {
          Eigen::VectorXd up = q, down = q, faster = qd, slower = qd;
          up[i] += h;
          down[i] -= h;
          faster[i] += h;
          slower[i] -= h;
          const auto [c_up, a_up] = at(up, qd, t);
          const auto [c_down, a_down] = at(down, qd, t);
          dc_dq.col(i) = (c_up - c_down) / (2 * h);
          da_dqd.col(i) = (at(q, faster, t).first - at(q, slower, t).first) / (2 * h);
          for (int k = 0; k < s; ++k)
            da_dq[k].col(i) = (a_up.row(k) - a_down.row(k)).transpose() / (2 * h);  // (j, i) = dA_kj/dq_i
        }
        const Eigen::VectorXd dc_dt = (at(q, qd, t + h).first - at(q, qd, t - h).first) / (2 * h);
        compare(a, da_dqd);
        compare(dc, dc_dq);
        compare(gamma, dc_dq * qd + dc_dt);
        for (int k = 0; k < s; ++k)
          compare(derivatives.middleCols(k * n, n), da_dq[k]);
      }
    }
    EXPECT_LE(worst, 1e-7);
  }
}

// An integrable velocity constraint is a holonomic one in disguise, refused with the reason (Frobenius' condition),
// as are the bad ones, each named with its place.
TEST(VelocityConstraints, IntegrableAndBadOnesAreNamedWithTheirPlace)
{
  const std::string head =
      "name: v\nparameters: {m: 1.0, w: 2.0}\ncoordinates: [{name: x}, {name: y}, {name: th}]\n"
      "bodies: [{name: b, mass: m, position: [x, y], angle: th, inertia: m}]\n"
      "initial_position: [0.5, 0.25, 0.1]\ninitial_velocity: [0, 0, 0]\nvelocity_constraints:\n";
  const auto bad = [&](const std::string& constraints, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(head + constraints, "bad.yaml"); }, words); };
  // x' - y' = 0 is d(x - y)/dt = 0; y x' + x y' = 0 is d(x y)/dt = 0; th' - w = 0 is d(th - w t)/dt = 0; and
  // cos(th) x' + sin(th) y' = 0 with th' = 0 beside it are together d(x cos(th) + y sin(th))/dt = 0, th = const.
  bad("  - {name: c, coefficients: [1, -1, 0]}\n",
      {"bad.yaml:8:", "velocity constraint 'c' is integrable", "holonomic constraint in disguise", "constraints"});
  bad("  - {name: c, coefficients: [y, x, 0]}\n", {"bad.yaml:8:", "'c' is integrable"});
  bad("  - {name: c, coefficients: [0, 0, 1], term: -w}\n", {"bad.yaml:8:", "'c' is integrable"});
  bad("  - {name: c, coefficients: [cos(th), sin(th), 0]}\n  - {name: d, coefficients: [0, 0, 1]}\n",
      {"bad.yaml:9:", "'d' is integrable"});
  bad("  - {name: c, coefficients: [1, 0]}\n", {"bad.yaml:8:", "velocity constraint 'c': coefficients must list 3"});
  bad("  - {name: c, coefficients: [x_dot, 0, 0]}\n", {"bad.yaml:8:", "coefficients[0]", "unknown symbol 'x_dot'"});
  bad("  - {coefficients: [1, 0, 0]}\n", {"bad.yaml:8:", "velocity constraint 1 has no name"});
  bad("  - {name: c, coefficients: [-sin(th), cos(th), 0], speed: 1}\n", {"bad.yaml:8:", "speed"});
  bad("  - {name: x, coefficients: [-sin(th), cos(th), 0]}\n", {"bad.yaml:8:", "'x' is used twice"});
  bad("  - {name: c, coefficients: [-sin(th), cos(th), 0]}\n  - {name: d, coefficients: [-sin(th), cos(th), 0]}\n",
      {"bad.yaml:", "dependent at the initial state", "rank 1 of 2"});
  bad("  - {name: c, coefficients: [1, 0, 0]}\n  - {name: d, coefficients: [0, 1, 0]}\n"
      "  - {name: e, coefficients: [0, 0, 1]}\n",
      {"bad.yaml:8:", "leave no freedom of motion"});
  // th' - y x' = 0 is not integrable in (x, y, th) (w ^ dw = -dth ^ dy ^ dx), but beside the kept y = 0 it is th' = 0:
  // judged on the holonomic constraints' level sets, it is refused.
  const std::string railed =
      "name: v\nparameters: {m: 1.0}\ncoordinates: [{name: x}, {name: y}, {name: th}]\n"
      "bodies: [{name: b, mass: m, position: [x, y], angle: th, inertia: m}]\n"
      "initial_position: [0.5, 0, 0.1]\ninitial_velocity: [1, 0, 0]\n"
      "velocity_constraints: [{name: c, coefficients: [-y, 0, 1]}]\n";
  EXPECT_EQ(parseSystemFile(railed, "free.yaml").derivation.nonholonomic_constraints, 1);
  expectInvalid([&] { parseSystemFile(railed + "constraints: [{name: rail, f: y}]\n", "bad.yaml"); },
                {"bad.yaml:7:", "velocity constraint 'c' is integrable"});
  expectInvalid(
      [&]
      {
        parseSystemFile(
            "name: v\nparameters: {I: 1.0}\ncoordinates: [{name: x}]\n"
            "particles: [{name: p, mass: 1, position: [x, 0]}]\n",
            "bad.yaml");
      },
      {"bad.yaml:2:", "the name 'I' is a constant in expressions", "imaginary unit"});
  expectInvalid(
      [&]
      {
        parseSystemFile(
            "name: v\nparameters: {m: 1.0}\ncoordinates: [{name: x}, {name: y}, {name: th}]\n"
            "bodies: [{name: b, mass: m, position: [x, y], angle: th, inertia: m}]\n"
            "initial_velocity: [0, 1, 0]\n"
            "velocity_constraints: [{name: blade, coefficients: [-sin(th), cos(th), 0]}]\n",
            "bad.yaml");
      },
      {"bad.yaml:6:", "the initial velocity breaks the velocity constraint 'blade'", "A q' + a0 = 1"});
}

}  // namespace
