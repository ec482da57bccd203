// Rigid bodies in space (`dimension: 3`): the examples in system_files/ against closed forms written out here
// independently of the derivation: Lagrange's heavy symmetric top (its equations, steady precession, nutation between
// the turning points of the cubic in u = cos(theta), its three integrals), Euler's torque-free asymmetric body (the
// book tossed in the air: Jacobi's elliptic functions, the energy and |L| in space, the flip period 4 K(k) / omega_p),
// the rod pendulum in 3-D (its equations and its steady cone); the same free body with a unit quaternion's four
// coordinates and its norm kept as a constraint; the loads' generalised forces; the frames against R(q); and every
// bad input named with its place.
#include <cmath>
#include <functional>
#include <random>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string file(const char* name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name;
}

double parameter(const SystemFile& f, const std::string& name)
{
  for (std::size_t i = 0; i < f.parameters.size(); ++i)
    if (f.parameters[i].name == name)
      return f.parameter_values[i];
  throw std::invalid_argument("no parameter " + name);
}

Eigen::Matrix3d rotationX(double a)
{
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rotationZ(double a)
{
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Z-X-Z Euler angles: R = Rz(psi) Rx(theta) Rz(phi), and the angular velocity in body axes (Goldstein 4.87).
Eigen::Matrix3d eulerRotation(double psi, double theta, double phi)
{
  return rotationZ(psi) * rotationX(theta) * rotationZ(phi);
}
Eigen::Vector3d eulerBodyRate(double theta, double phi, double psi_dot, double theta_dot, double phi_dot)
{
  return Eigen::Vector3d(psi_dot * std::sin(theta) * std::sin(phi) + theta_dot * std::cos(phi),
                         psi_dot * std::sin(theta) * std::cos(phi) - theta_dot * std::sin(phi),
                         psi_dot * std::cos(theta) + phi_dot);
}

// The heavy symmetric top, A = I_1 + m l^2 about the pivot, C = I_3, omega_3 = phi' + psi' cos(theta):
//   A theta'' = A psi'^2 sin cos - C omega_3 psi' sin + m g l sin,
//   d/dt p_psi = 0 with p_psi = A psi' sin^2 + C omega_3 cos, and omega_3' = 0.
struct Top
{
  double A, C, mgl;
  Eigen::Vector3d acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const
  {
    const double s = std::sin(q[1]), c = std::cos(q[1]);
    const double w3 = qd[2] + qd[0] * c;
    const double theta = (A * qd[0] * qd[0] * s * c - C * w3 * qd[0] * s + mgl * s) / A;
    const double psi = (C * w3 * qd[1] * s - 2 * A * qd[0] * qd[1] * s * c) / (A * s * s);
    return Eigen::Vector3d(psi, theta, qd[0] * qd[1] * s - psi * c);
  }
  // E, p_psi, p_phi.
  Eigen::Vector3d integrals(const State& x) const
  {
    const double s = std::sin(x.position[1]), c = std::cos(x.position[1]);
    const double w3 = x.velocity[2] + x.velocity[0] * c;
    return Eigen::Vector3d(
        0.5 * A * (x.velocity[1] * x.velocity[1] + x.velocity[0] * x.velocity[0] * s * s) + 0.5 * C * w3 * w3 + mgl * c,
        A * x.velocity[0] * s * s + C * w3 * c, C * w3);
  }
};

Top topOf(const SystemFile& f)
{
  const double m = parameter(f, "m"), l = parameter(f, "l");
  return {parameter(f, "I_1") + m * l * l, parameter(f, "I_3"), m * parameter(f, "g") * l};
}

}  // namespace

// The top's q'' against the closed form at 1,000 random states (1e-12), and its counts: B = 1, n = 3, K_H = 6 - 3.
TEST(SpatialBodies, HeavyTopMatchesItsEquations)
{
  const SystemFile f = readSystemFile(file("heavy_top.yaml"));
  EXPECT_EQ(f.derivation.dimension, 3);
  EXPECT_EQ(f.derivation.bodies(), 1);
  EXPECT_EQ(f.derivation.holonomic_constraints, 3);
  const auto model = compileSystemModel(f);
  const Top top = topOf(f);
  std::mt19937_64 rng(35);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    Eigen::VectorXd q(3), qd(3), qdd(3), force(3), u = Eigen::VectorXd::Zero(2);
    q << uniform(rng, -3, 3), uniform(rng, 0.1, 3.0), uniform(rng, -3, 3);
    qd << uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -200, 200);
    double l = 0.0;
    model->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), nullptr, qdd.data(), force.data(), &l);
    const Eigen::Vector3d expected = top.acceleration(q, qd);
    worst = std::max(worst, (qdd - expected).lpNorm<Eigen::Infinity>() / (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
}

// Steady precession: at theta_0 with spin omega_3, theta'' = 0 needs A cos(theta_0) psi'^2 - C omega_3 psi' + m g l =
// 0; started at either root, theta stays at theta_0 to 1e-9 rad over 10 s. Measured: 1.0e-13 (slow), 8.4e-12 (fast).
TEST(SpatialBodies, HeavyTopPrecessesSteadily)
{
  const SystemFile f = readSystemFile(file("heavy_top.yaml"));
  const auto model = compileSystemModel(f);
  const Top top = topOf(f);
  const double theta0 = 0.6, w3 = 150.0, c = std::cos(theta0);
  const double root = std::sqrt(top.C * top.C * w3 * w3 - 4 * top.A * c * top.mgl);
  for (const double psi_dot : {(top.C * w3 - root) / (2 * top.A * c), (top.C * w3 + root) / (2 * top.A * c)})
  {
    SCOPED_TRACE(psi_dot);
    Simulation sim(model, IntegratorOptions{},
                   State{vector({0.0, theta0, 0.0}), vector({psi_dot, 0.0, w3 - psi_dot * c})});
    double worst = 0.0;
    for (int i = 1; i <= 1000; ++i)
    {
      sim.advanceTo(0.01 * i);
      worst = std::max(worst, std::abs(sim.state().position[1] - theta0));
    }
    EXPECT_LE(worst, 1e-9);
    EXPECT_NEAR(sim.state().position[0], 10.0 * psi_dot, 1e-7 * 10.0 * psi_dot);  // precessing at that rate
  }
}

// Released at theta_0 with spin and no precession (psi' = theta' = 0): with u = cos(theta), a = C omega_3 / A and
// b = 2 m g l / A, energy and p_psi give u'^2 = (u_0 - u) (b (1 - u^2) - a^2 (u_0 - u)), so theta swings between
// theta_0 and the root u_1 of b (1 - u^2) = a^2 (u_0 - u) below u_0. Sampled every 0.5 ms for 10 s, theta stays in
// [theta_0, theta_1] to 1e-9 and reaches both (1e-6; measured 2.3e-10 short of theta_1); E, p_psi and p_phi stay
// constant to 1e-10 relative (measured 1.2e-11 with CVODE at 1e-13; at the default 1e-12, 1.1e-10).
TEST(SpatialBodies, HeavyTopNutatesBetweenItsTurningPoints)
{
  const SystemFile f = readSystemFile(file("heavy_top.yaml"));
  const auto model = compileSystemModel(f);
  const Top top = topOf(f);
  const double theta0 = 0.6, w3 = 60.0, u0 = std::cos(theta0);
  const double a = top.C * w3 / top.A, b = 2 * top.mgl / top.A;
  // b u^2 - a^2 u + (a^2 u0 - b) = 0: the root below u0 (the other one is above 1).
  const double u1 = (a * a - std::sqrt(a * a * a * a - 4 * b * (a * a * u0 - b))) / (2 * b);
  const double theta1 = std::acos(u1);
  ASSERT_GT(theta1, theta0);
  const State start{vector({0.0, theta0, 0.0}), vector({0.0, 0.0, w3})};
  IntegratorOptions tight;
  tight.rel_tol = tight.abs_tol = 1e-13;
  Simulation sim(model, tight, start);
  const Eigen::Vector3d integrals0 = top.integrals(start);
  double lowest = theta0, highest = theta0, drift = 0.0;
  for (int i = 1; i <= 20000; ++i)
  {
    sim.advanceTo(0.0005 * i);
    const State x = sim.state();
    lowest = std::min(lowest, x.position[1]);
    highest = std::max(highest, x.position[1]);
    drift = std::max(drift, ((top.integrals(x) - integrals0).array() / integrals0.array().abs()).abs().maxCoeff());
  }
  EXPECT_GE(lowest, theta0 - 1e-9);
  EXPECT_LE(highest, theta1 + 1e-9);
  EXPECT_NEAR(highest, theta1, 1e-6);
  EXPECT_LE(drift, 1e-10) << (top.integrals(sim.state()) - integrals0).transpose() << " of " << integrals0.transpose();
}

// The book tossed in the air, turning about a direction near its intermediate axis. With I_1 < I_2 < I_3 and
// L^2 > 2 E I_2 (Landau and Lifshitz, Mechanics, 37):
//   Omega_1 = sqrt((2 E I_3 - L^2) / (I_1 (I_3 - I_1))) cn(tau, k), Omega_2 = sqrt((2 E I_3 - L^2) / (I_2 (I_3 - I_2)))
//   sn(tau, k), Omega_3 = sqrt((L^2 - 2 E I_1) / (I_3 (I_3 - I_1))) dn(tau, k), tau = omega_p t,
//   omega_p = sqrt((I_3 - I_2) (L^2 - 2 E I_1) / (I_1 I_2 I_3)), k^2 = (I_2 - I_1) (2 E I_3 - L^2) /
//   ((I_3 - I_2) (L^2 - 2 E I_1)).
// Started at tau = 0 (Omega_2 = 0) with L along world z, the Euler angles' Omega follows it to 1e-9 rad/s over 20 s, E
// and L in space stay constant (1e-10 relative), Omega_2 changes sign every 2 K(k) / omega_p (the flip, 18 crossings,
// each to 3e-8 s, located between 1 ms samples), and the centre of mass flies its parabola (1e-9 m). Measured with
// CVODE at 1e-15, k = 0.826: 1.6e-11 rad/s, 1.2e-13, 8.6e-14, 5.8e-9 s, 1.3e-10 m (at 1e-14 the rate is off by
// 1.0e-9, at the default 1e-12 by 1e-7: the motion near the separatrix amplifies the local errors).
// The book's inertia, a state past the separatrix (L^2 above 2 E I_2, k = 0.826) at tau = 0 (Omega_2 = 0) with
// L along world z, and its closed form (see TumblingBookFollowsJacobisEllipticFunctions).
struct FreeBook
{
  explicit FreeBook(const SystemFile& f)
  {
    const double m = parameter(f, "m"), a = parameter(f, "a"), b = parameter(f, "b"), c = parameter(f, "c");
    inertia = Eigen::Vector3d(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
    const double I1 = inertia[0], I2 = inertia[1], I3 = inertia[2];
    energy2 = inertia.dot(omega0.cwiseProduct(omega0));
    L2 = inertia.cwiseProduct(omega0).squaredNorm();
    rate = std::sqrt((I3 - I2) * (L2 - energy2 * I1) / (I1 * I2 * I3));
    k = std::sqrt((I2 - I1) * (energy2 * I3 - L2) / ((I3 - I2) * (L2 - energy2 * I1)));
    amplitude = Eigen::Vector3d(std::sqrt((energy2 * I3 - L2) / (I1 * (I3 - I1))),
                                std::sqrt((energy2 * I3 - L2) / (I2 * (I3 - I2))),
                                std::sqrt((L2 - energy2 * I1) / (I3 * (I3 - I1))));
    // R^T e_z = (sin(theta) sin(phi), sin(theta) cos(phi), cos(theta)), the third row of R, is L / |L|.
    const Eigen::Vector3d n = inertia.cwiseProduct(omega0) / std::sqrt(L2);
    theta = std::acos(n[2]);
    phi = std::atan2(n[0], n[1]);
  }
  Eigen::Vector3d rateAt(double t) const
  {
    double cn = 0.0, dn = 0.0;
    const double sn = boost::math::jacobi_elliptic(k, rate * t, &cn, &dn);
    return amplitude.cwiseProduct(Eigen::Vector3d(cn, sn, dn));
  }

  const Eigen::Vector3d omega0{6.0, 0.0, 4.0};
  Eigen::Vector3d inertia, amplitude;
  double energy2, L2, rate, k, theta, phi;
};

TEST(SpatialBodies, TumblingBookFollowsJacobisEllipticFunctions)
{
  const SystemFile f = readSystemFile(file("tumbling_book.yaml"));
  EXPECT_EQ(f.derivation.holonomic_constraints, 0);  // 6B - n: a free body
  const auto model = compileSystemModel(f);
  const FreeBook book(f);
  const Eigen::Vector3d& inertia = book.inertia;
  const double I1 = inertia[0], I2 = inertia[1], I3 = inertia[2], g = parameter(f, "g");
  ASSERT_GT(book.L2, book.energy2 * I2);
  ASSERT_NEAR(book.amplitude[0], book.omega0[0], 1e-12);
  ASSERT_NEAR(book.amplitude[2], book.omega0[2], 1e-12);
  const double theta = book.theta, phi = book.phi;
  const Eigen::Vector3d& omega0 = book.omega0;
  const double psi_dot = (omega0[0] * std::sin(phi) + omega0[1] * std::cos(phi)) / std::sin(theta);
  const double theta_dot = omega0[0] * std::cos(phi) - omega0[1] * std::sin(phi);
  const double phi_dot = omega0[2] - psi_dot * std::cos(theta);
  const State start{vector({0.0, 0.0, 1.0, 0.0, theta, phi}), vector({0.3, 0.0, 5.0, psi_dot, theta_dot, phi_dot})};
  ASSERT_LE((eulerBodyRate(theta, phi, psi_dot, theta_dot, phi_dot) - omega0).norm(), 1e-14);

  IntegratorOptions tight;
  tight.rel_tol = tight.abs_tol = 1e-15;  // see above
  Simulation sim(model, tight, start);
  const Eigen::Vector3d L0 = eulerRotation(0.0, theta, phi) * inertia.cwiseProduct(omega0);
  double worst_rate = 0.0, worst_momentum = 0.0, worst_energy = 0.0, worst_centre = 0.0, worst_flip = 0.0;
  const double flip = 2.0 * boost::math::ellint_1(book.k) / book.rate;  // half the period 4 K(k) / omega_p
  int flips = 0;
  double previous = 0.0;
  for (int i = 1; i <= 20000; ++i)
  {
    const double t = 0.001 * i;
    sim.advanceTo(t);
    const State x = sim.state();
    const Eigen::VectorXd& q = x.position;
    const Eigen::VectorXd& qd = x.velocity;
    const Eigen::Vector3d omega = eulerBodyRate(q[4], q[5], qd[3], qd[4], qd[5]);
    worst_rate = std::max(worst_rate, (omega - book.rateAt(t)).norm());
    const Eigen::Vector3d L = eulerRotation(q[3], q[4], q[5]) * inertia.cwiseProduct(omega);
    worst_momentum = std::max(worst_momentum, (L - L0).norm() / L0.norm());
    worst_energy =
        std::max(worst_energy, std::abs(inertia.dot(omega.cwiseProduct(omega)) - book.energy2) / book.energy2);
    const Eigen::Vector3d centre(0.3 * t, 0.0, 1.0 + 5.0 * t - 0.5 * g * t * t);
    worst_centre = std::max(worst_centre, (q.head<3>() - centre).norm());
    // A sign change of Omega_2, located by one Newton step from the later sample with Euler's Omega_2' (its second
    // derivative vanishes where sn does, so the step's error is third order).
    if (i > 1 && (previous < 0.0) != (omega[1] < 0.0))
    {
      const double slope = (I3 - I1) * omega[2] * omega[0] / I2;
      ++flips;
      worst_flip = std::max(worst_flip, std::abs(t - omega[1] / slope - flips * flip));
    }
    previous = omega[1];
  }
  EXPECT_LE(worst_rate, 1e-9) << "k = " << book.k;
  EXPECT_LE(worst_momentum, 1e-10);
  EXPECT_LE(worst_energy, 1e-10);
  EXPECT_LE(worst_centre, 1e-9);
  EXPECT_GE(flips, 10);
  EXPECT_LE(worst_flip, 3e-8);
}

// The rod pendulum in 3-D, I = m L^2 / 3 about the pivot, d = L / 2: theta'' = sin cos phi'^2 - (m g d / I) sin,
// phi'' = -2 cos theta' phi' / sin (1,000 random states, 1e-12); on its steady cone from the file's state theta stays
// at theta_0 to 1e-9 rad over 10 s at phi' = sqrt(3 g / (2 L cos(theta_0))); a push at the free end has the
// generalised force of F e_x at r_end = 2 r_c.
TEST(SpatialBodies, RodPendulumSwingsOnItsCone)
{
  const SystemFile f = readSystemFile(file("rod_pendulum_3d.yaml"));
  EXPECT_EQ(f.derivation.holonomic_constraints, 4);  // 6B - n
  const auto model = compileSystemModel(f);
  const double L = parameter(f, "L"), g = parameter(f, "g");
  std::mt19937_64 rng(36);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    Eigen::VectorXd q(2), qd(2), qdd(2), force(2), u(1);
    q << uniform(rng, 0.1, 3.0), uniform(rng, -3, 3);
    qd << uniform(rng, -5, 5), uniform(rng, -5, 5);
    u << uniform(rng, -2, 2);
    double lagrangian = 0.0;
    model->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), nullptr, qdd.data(), force.data(), &lagrangian);
    const double s = std::sin(q[0]), c = std::cos(q[0]), I = L * L / 3;  // m = 1 kg
    // The push F e_x at r_end = L (sin cos(phi), sin sin(phi), -cos): Q = F L (cos cos(phi), -sin sin(phi)).
    const Eigen::Vector2d Q(u[0] * L * c * std::cos(q[1]), -u[0] * L * s * std::sin(q[1]));
    const Eigen::Vector2d expected(s * c * qd[1] * qd[1] - g * L / 2 / I * s + Q[0] / I,
                                   -2 * c * qd[0] * qd[1] / s + Q[1] / (I * s * s));
    worst = std::max(worst, (qdd - expected).lpNorm<Eigen::Infinity>() / (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
  const double theta0 = f.initial_position[0];
  EXPECT_NEAR(f.initial_velocity[1], std::sqrt(3 * g / (2 * L * std::cos(theta0))), 1e-12);
  Simulation sim(model, IntegratorOptions{}, State{vector({theta0, 0.0}), vector({0.0, f.initial_velocity[1]})});
  double cone = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    sim.advanceTo(0.01 * i);
    cone = std::max(cone, std::abs(sim.state().position[0] - theta0));
  }
  EXPECT_LE(cone, 1e-9);
}

// The same free body with a unit quaternion's four coordinates and their norm kept as a constraint (a `rotation`
// matrix, integrated by IDA): from the same state as the Euler angles', its body rate 2 vec(q* q') follows the same
// elliptic functions to 5e-8 rad/s over 20 s (measured 8.0e-9 with IDA at 1e-14; at its default 1e-12, 1e-6: IDA's
// BDF is less accurate than CVODE's Adams here), and |q| stays 1 to 1e-10 (measured 1.7e-14).
TEST(SpatialBodies, QuaternionBookFollowsTheSameSolution)
{
  const SystemFile f = readSystemFile(file("tumbling_book_quaternion.yaml"));
  EXPECT_EQ(f.derivation.holonomic_constraints, 1);  // the kept norm, with E = 1: M = 6B + E - K_H = 6
  EXPECT_EQ(f.derivation.lagrangian_coordinates, 1);
  const auto model = compileSystemModel(f);
  ASSERT_TRUE(model->keepsConstraints());
  const FreeBook book(f);
  const Eigen::Quaterniond q0(eulerRotation(0.0, book.theta, book.phi));
  const Eigen::Quaterniond rate0 = q0 * Eigen::Quaterniond(0.0, book.omega0[0], book.omega0[1], book.omega0[2]);
  const State start{vector({0.0, 0.0, 1.0, q0.w(), q0.x(), q0.y(), q0.z()}),
                    vector({0.3, 0.0, 5.0, rate0.w() / 2, rate0.x() / 2, rate0.y() / 2, rate0.z() / 2})};
  IntegratorOptions ida;
  ida.type = IntegratorType::kIda;
  ida.rel_tol = ida.abs_tol = 1e-14;
  Simulation sim(model, ida, start);
  double worst_rate = 0.0, worst_norm = 0.0;
  for (int i = 1; i <= 2000; ++i)
  {
    const double t = 0.01 * i;
    sim.advanceTo(t);
    const State x = sim.state();
    const Eigen::Quaterniond q(x.position[3], x.position[4], x.position[5], x.position[6]);
    const Eigen::Quaterniond qd(x.velocity[3], x.velocity[4], x.velocity[5], x.velocity[6]);
    const Eigen::Vector3d omega = 2.0 * (q.conjugate() * qd).vec();
    worst_rate = std::max(worst_rate, (omega - book.rateAt(t)).norm());
    worst_norm = std::max(worst_norm, std::abs(q.norm() - 1.0));
  }
  EXPECT_LE(worst_rate, 5e-8);
  EXPECT_LE(worst_norm, 1e-10);
}

// The loads' generalised forces (world torque tau_z about world z, body torque tau_spin about the symmetry axis; the
// rod's push F e_x at its free end is in RodPendulumSwingsOnItsCone): omega_z = psi' + phi' cos(theta) and
// Omega_3 = psi' cos(theta) + phi', so Q = tau_z (1, 0, cos(theta)) + tau_spin (cos(theta), 0, 1), at 1,000 random
// states (1e-13).
TEST(SpatialBodies, TorquesInWorldAndBodyAxes)
{
  const auto model = compileSystemModel(readSystemFile(file("heavy_top.yaml")));
  std::mt19937_64 rng(37);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    Eigen::VectorXd q(3), qd(3), u(2), qdd(3), force(3);
    q << uniform(rng, -3, 3), uniform(rng, 0.1, 3.0), uniform(rng, -3, 3);
    qd << uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -5, 5);
    u << uniform(rng, -2, 2), uniform(rng, -2, 2);
    double l = 0.0;
    model->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), nullptr, qdd.data(), force.data(), &l);
    const double c = std::cos(q[1]);
    worst = std::max(worst, (force - Eigen::Vector3d(u[0] + u[1] * c, 0.0, u[0] * c + u[1])).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(worst, 1e-13);
}

// Each body's frame is at its centre of mass turned by R(q): the top's frame against Rz(psi) Rx(theta) Rz(phi) and
// R (0, 0, l), the book's against its Euler angles and (x, y, z), the quaternion book's against the quaternion's
// matrix, at 200 random states each (1e-12), and its shape drawn in that frame along the body's own axes.
TEST(SpatialBodies, FramesAreTheBodiesAxes)
{
  std::mt19937_64 rng(38);
  const auto check = [&](const char* name, const std::function<Eigen::VectorXd()>& draw,
                         const std::function<Eigen::Isometry3d(const Eigen::VectorXd&)>& expected)
  {
    SCOPED_TRACE(name);
    const auto model = compileSystemModel(readSystemFile(file(name)));
    const SystemDescription& d = model->description();
    ASSERT_EQ(d.bodies.size(), 1u);
    EXPECT_TRUE(d.bodies[0].spatial);
    const std::vector<int> parents = frameParents(d.name, d.frames, model->coordinateCount(), d.points());
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial)
    {
      const Eigen::VectorXd q = draw();
      const auto positions = model->pointsInWorld(q, 0.0);
      const auto rotations = model->bodyRotationsInWorld(q, 0.0);
      const Eigen::Isometry3d frame = rootTransforms(d.frames, parents, q, &positions, &rotations).back();
      const Eigen::Isometry3d want = expected(q);
      worst =
          std::max({worst, (frame.translation() - want.translation()).norm(), (frame.linear() - want.linear()).norm()});
    }
    EXPECT_LE(worst, 1e-12);
  };
  const auto placed = [](const Eigen::Matrix3d& r, const Eigen::Vector3d& at)
  {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = at;
    return t;
  };
  check(
      "heavy_top.yaml",
      [&] {
        return vector({uniform(rng, -3, 3), uniform(rng, 0.1, 3), uniform(rng, -3, 3)});
      },
      [&](const Eigen::VectorXd& q)
      {
        const Eigen::Matrix3d r = eulerRotation(q[0], q[1], q[2]);
        return placed(r, r * Eigen::Vector3d(0, 0, 0.05));
      });
  check(
      "tumbling_book.yaml",
      [&]
      {
        return vector({uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -3, 3),
                       uniform(rng, 0.1, 3), uniform(rng, -3, 3)});
      },
      [&](const Eigen::VectorXd& q) { return placed(eulerRotation(q[3], q[4], q[5]), q.head<3>()); });
  check(
      "tumbling_book_quaternion.yaml",
      [&]
      {
        const Eigen::Quaterniond unit = Eigen::Quaterniond::UnitRandom();
        return vector(
            {uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1), unit.w(), unit.x(), unit.y(), unit.z()});
      },
      [&](const Eigen::VectorXd& q)
      { return placed(Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix(), q.head<3>()); });

  // The shapes in their frames: the top's cylinder and the book's box along their own axes.
  const auto visuals = [](const char* name)
  { return compileSystemFormulations(readSystemFile(file(name))).presentation.shapes(1000.0); };
  const auto top = visuals("heavy_top.yaml");
  const auto book = visuals("tumbling_book.yaml");
  ASSERT_FALSE(top.empty());
  EXPECT_EQ(top.back().kind, VisualInfo::kAxialCylinder);
  EXPECT_NEAR(top.back().size[0], 0.1, 1e-15);  // the diameter
  EXPECT_NEAR(top.back().size[2], 0.01, 1e-15);
  ASSERT_FALSE(book.empty());
  EXPECT_EQ(book.back().kind, VisualInfo::kBox);
  EXPECT_EQ(book.back().size, (std::array<double, 3>{0.2, 0.15, 0.03}));
}

// Every bad spatial body is refused with its place and what is wrong.
TEST(SpatialBodies, EveryBadSpatialBodyIsNamedWithItsPlace)
{
  const std::string head =
      "name: b\ndimension: 3\nparameters: {m: 1.0, L: 1.0}\ncoordinates: [{name: a}, {name: e}, {name: s}]\nbodies:\n";
  const std::string turns = "orientation: [{z: a}, {x: e}, {z: s}]";
  const auto bad = [&](const std::string& body, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(head + body, "bad.yaml"); }, words); };
  bad("  - {name: top, mass: m, position: [0, 0, 0], inertia: {ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "body 'top' has no orientation", "nor rotation"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns +
          ", rotation: [[1]], inertia: {ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "has both orientation and rotation"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], orientation: [{w: a}], inertia: {ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "body 'top': orientation[0]: unknown axis 'w'"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], orientation: [{z: a, x: e}], inertia: {ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "orientation[0] must be one rotation"});
  bad("  - {name: top, mass: m, position: [0, 0], " + turns + ", inertia: {ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "body 'top': position must be [x, y, z]"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", inertia: {ixx: m, iyy: m}}\n",
      {"bad.yaml:6:", "body 'top': inertia has no izz"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", inertia: {ixx: m, iyy: m, izz: m, jxy: 0}}\n",
      {"bad.yaml:6:", "unknown key 'jxy'"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", inertia: {ixx: 0.1, iyy: 0.1, izz: 0.5}}\n",
      {"bad.yaml:6:", "body 'top': the inertia tensor has principal moments", "which no body has"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", shape: {cone: L}}\n",
      {"bad.yaml:6:", "body 'top': unknown shape 'cone'", "cylinder: {radius, length}"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", shape: {box: [L, L]}}\n",
      {"bad.yaml:6:", "shape box must be [a, b, c]"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns + ", shape: {cylinder: {radius: L}}}\n",
      {"bad.yaml:6:", "shape cylinder has no length"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], rotation: [[1, 0, 0], [0, 1, 0]], inertia: {ixx: m, iyy: m, "
      "izz: m}}\n",
      {"bad.yaml:6:", "rotation must be a 3x3 matrix"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2*cos(a)]], inertia: "
      "{ixx: m, iyy: m, izz: m}}\n",
      {"bad.yaml:6:", "body 'top': rotation is no rotation at the initial state", "|R^T R - 1| = 3", "det R = 2"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns +
          ", inertia: {ixx: m, iyy: m, izz: m}}\n"
          "inputs: [{name: F, body: top, force: [F, 0]}]\n",
      {"bad.yaml:7:", "input 'F': force must be [F_x, F_y, F_z]"});
  bad("  - {name: top, mass: m, position: [0, 0, 0], " + turns +
          ", inertia: {ixx: m, iyy: m, izz: m}}\n"
          "inputs: [{name: F, body: top, body_torque: [F, 0, q]}]\n",
      {"bad.yaml:7:", "input 'F': body_torque", "unknown symbol 'q'"});
  // Seven coordinates for one body in space need a kept constraint (a quaternion's norm) or a Lagrangian term.
  expectInvalid(
      [&]
      {
        parseSystemFile(
            "name: b\ndimension: 3\nparameters: {m: 1.0}\ncoordinates: [{name: x}, {name: y}, {name: z}, "
            "{name: a}, {name: e}, {name: s}, {name: w}]\nbodies: [{name: top, mass: m, position: [x, y, "
            "z], " +
                turns + ", inertia: {ixx: m, iyy: m, izz: m}}]\n",
            "bad.yaml");
      },
      {"bad.yaml:4:", "7 coordinates for 0 particle(s) and 1 rigid body in space: at most 3N + 6B = 6"});
}

// The variational integrator on the top (midpoint rule, 0.1 ms steps, 2 s): its discrete Euler-Lagrange equations
// keep the momenta of the cyclic psi and phi exactly (discrete Noether: measured 3.4e-16 and 1.9e-16 relative,
// required 1e-12) and the energy bounded (measured 1.0e-9 relative, required 1e-6), where nothing was tuned to the top.
TEST(SpatialBodies, VariationalIntegratorKeepsTheTopsMomenta)
{
  const SystemFile f = readSystemFile(file("heavy_top.yaml"));
  const auto model = compileSystemModel(f);
  const Top top = topOf(f);
  IntegratorOptions midpoint;
  midpoint.type = IntegratorType::kVariational;
  midpoint.variational_step = 1e-4;
  const State start{vector({0.0, 0.6, 0.0}), vector({0.0, 0.0, 60.0})};
  Simulation sim(model, midpoint, start);
  const Eigen::Vector3d integrals0 = top.integrals(start);
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  for (int i = 1; i <= 200; ++i)
  {
    sim.advanceTo(0.01 * i);
    drift =
        drift.cwiseMax(((top.integrals(sim.state()) - integrals0).array() / integrals0.array().abs()).abs().matrix());
  }
  EXPECT_LE(drift[0], 1e-6);
  EXPECT_LE(drift[1], 1e-12);
  EXPECT_LE(drift[2], 1e-12);
}

// linearize at a state of steady precession: psi and phi are cyclic, so A does not depend on them, and besides the
// zero eigenvalues of the cyclic coordinates it has +-i omega_n, the nutation frequency of the reduced system,
// omega_n^2 = V''(theta_0) / A with V(theta) = (p_psi - p_phi cos(theta))^2 / (2 A sin^2(theta)) + m g l cos(theta)
// (V'' here by a five-point difference, good to 1e-9 relative; required 1e-7, measured 2.8e-11).
TEST(SpatialBodies, LinearisedTopNutatesAtTheReducedFrequency)
{
  const SystemFile f = readSystemFile(file("heavy_top.yaml"));
  const auto model = compileSystemModel(f);
  const Top top = topOf(f);
  const double theta0 = 0.6, w3 = 150.0, c = std::cos(theta0);
  const double psi_dot = (top.C * w3 - std::sqrt(top.C * top.C * w3 * w3 - 4 * top.A * c * top.mgl)) / (2 * top.A * c);
  const State steady{vector({0.3, theta0, 0.2}), vector({psi_dot, 0.0, w3 - psi_dot * c})};
  const Eigen::Vector3d integrals = top.integrals(steady);
  const auto V = [&](double theta)
  {
    const double p = integrals[1] - integrals[2] * std::cos(theta);
    return p * p / (2 * top.A * std::sin(theta) * std::sin(theta)) + top.mgl * std::cos(theta);
  };
  const double h = 1e-3;
  const double second =
      (-V(theta0 + 2 * h) + 16 * V(theta0 + h) - 30 * V(theta0) + 16 * V(theta0 - h) - V(theta0 - 2 * h)) /
      (12 * h * h);
  const double omega_n = std::sqrt(second / top.A);
  const Linearization lin = linearize(*model, 0.0, steady, model->zeroInput());
  double largest = 0.0, real = 0.0;
  for (int k = 0; k < lin.eigenvalues.size(); ++k)
  {
    largest = std::max(largest, std::abs(lin.eigenvalues[k].imag()));
    real = std::max(real, std::abs(lin.eigenvalues[k].real()));
  }
  EXPECT_NEAR(largest, omega_n, 1e-7 * omega_n);
  EXPECT_LE(real, 1e-6 * omega_n);
}
