// Integrators behind one interface: SUNDIALS CVODE (Adams or BDF) and a fixed-step classic RK4 baseline.
//
// An integrator advances a state vector to requested output times. Inputs are held constant over each call to
// advance(); when they change, the caller calls initialize() at that boundary, so that no integrator's error control
// or multistep history straddles a discontinuity. What the vector holds is the caller's (Simulation's) business:
// each kind of integrator is built over the form it works on, an OdeSystem x' = f(t, x) for CVODE and RK4 (a DAE
// residual for IDA and the Model itself for a variational integrator sit beside it, each with its own make function
// here). Every integrator's own header is private to the core library; makeIntegrator is the way in.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace lagrangian_sim
{
/// The right-hand side an integrator works on.
class OdeSystem
{
public:
  virtual ~OdeSystem() = default;
  virtual int dimension() const = 0;
  /// x' = f(t, x). Never returns a non-finite entry: throws instead, and the integrator turns that into an
  /// IntegrationError (std::domain_error marks a configuration where f is undefined, which CVODE treats as
  /// recoverable by a smaller step). OdeForm::rhs enforces it, naming the input that made f overflow.
  virtual void rhs(double t, const double* x, double* xdot) = 0;
  /// df/dx, column-major dimension() x dimension().
  virtual void jacobian(double t, const double* x, double* jacobian) = 0;
  /// The event functions g_k(t, x), k < eventCount(): an advance() stops at the first time one of them crosses zero,
  /// located by the integrator's root finding (none by default).
  virtual int eventCount() const { return 0; }
  virtual void events(double /*t*/, const double* /*x*/, double* /*g*/) {}
};

/// A differential-algebraic system F(t, y, y') = 0 in residual form, for IDA: the constrained equations of motion.
class DaeSystem
{
public:
  virtual ~DaeSystem() = default;
  virtual int dimension() const = 0;
  /// 1 for each entry of y whose derivative appears (differential), 0 for an algebraic one (a multiplier), which
  /// IDA leaves out of its error test (the index-2 form needs that).
  virtual void differentialEntries(double* id) const = 0;
  /// F(t, y, y'). Throws like OdeSystem::rhs (std::domain_error: undefined here, a smaller step may help).
  virtual void residual(double t, const double* y, const double* yp, double* r) = 0;
  /// dF/dy + cj dF/dy', column-major dimension() x dimension().
  virtual void jacobian(double t, const double* y, const double* yp, double cj, double* jacobian) = 0;
  /// The event functions g_k(t, y, y'), as OdeSystem's.
  virtual int eventCount() const { return 0; }
  virtual void events(double /*t*/, const double* /*y*/, const double* /*yp*/, double* /*g*/) {}
};

enum class IntegratorType
{
  kCvodeAdams,  ///< CVODE, variable-order Adams-Moulton with fixed-point iteration (non-stiff)
  kCvodeBdf,    ///< CVODE, BDF with Newton iteration and a dense direct linear solver on the exact Jacobian (stiff)
  kRk4,         ///< classic fourth-order Runge-Kutta with a fixed step (a baseline, no error control)
  kIda,         ///< IDA, variable-order BDF on the DAE form (the only one that holds constraints), dense exact Jacobian
  kVariational,  ///< the discrete Euler-Lagrange equations of a Galerkin discrete Lagrangian (orders 2 to 8)
};

/// "cvode_adams", "cvode_bdf", "rk4", "ida" or "variational"; throws std::invalid_argument naming the parameter
/// otherwise.
IntegratorType parseIntegratorType(const std::string& name);
const char* toString(IntegratorType type);
/// The accepted names, for messages: "'cvode_adams', 'cvode_bdf', 'rk4', 'ida' or 'variational'".
const char* integratorTypeNames();

struct IntegratorOptions
{
  IntegratorType type = IntegratorType::kCvodeAdams;
  // Defaults chosen by measurement: at 1e-12 the energy of every system drifts by under 1e-9 relative over 100 s
  // (1e-10 lets the spring pendulum drift 1e-7), for about 30 % more right-hand-side evaluations than at 1e-10.
  double rel_tol = 1e-12;          ///< CVODE or IDA relative tolerance, dimensionless
  double abs_tol = 1e-12;          ///< CVODE or IDA absolute tolerance, in the SI unit of each state entry
  double rk4_step = 1e-4;          ///< RK4 step, s (shortened so that every output time is hit exactly)
  long max_steps = 500000;         ///< CVODE or IDA internal steps allowed in one advance()
  double variational_step = 1e-3;  ///< largest variational step, s (each output step is split into equal ones)
  long variational_order = 2;      ///< 2 (midpoint rule), 4, 6 or 8 (Gauss-Legendre Galerkin, order / 2 stages)

  /// Throws std::invalid_argument naming the bad option.
  void validate() const;
};

/// The solver failed (too much work, error test failures, an undefined right-hand side...). The message carries the
/// solver's own explanation.
class IntegrationError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

class Integrator
{
public:
  virtual ~Integrator() = default;
  /// (Re)starts at (t0, x0), discarding any history.
  virtual void initialize(double t0, const Eigen::VectorXd& x0) = 0;
  /// Advances to t_out >= the current time, or to the first zero of the system's event functions before it, and
  /// writes x there; returns the time reached. Throws IntegrationError; the integrator must then be initialize()d
  /// again.
  virtual double advance(double t_out, Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
  /// Right-hand-side evaluations since construction (a cost measure for benchmarks).
  virtual long rhsEvaluations() const = 0;
  /// Per event function, +1 (rising) or -1 (falling) if the last advance() stopped at its zero, else 0.
  const std::vector<int>& eventsFound() const { return events_found_; }

protected:
  std::vector<int> events_found_;
};

/// An integrator of a DaeSystem: advances (y, y') to requested output times.
class DaeIntegrator
{
public:
  virtual ~DaeIntegrator() = default;
  /// (Re)starts at (t0, y0, y0'), which must be consistent (F = 0): the caller computes them.
  virtual void initialize(double t0, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0) = 0;
  /// Advances to t_out >= the current time, or to the first zero of the system's event functions before it, and
  /// writes y there; returns the time reached. Throws IntegrationError; then initialize() again.
  virtual double advance(double t_out, Eigen::VectorXd& y) = 0;
  virtual std::string name() const = 0;
  /// Residual evaluations since construction.
  virtual long residualEvaluations() const = 0;
  /// As Integrator's.
  const std::vector<int>& eventsFound() const { return events_found_; }

protected:
  std::vector<int> events_found_;
};

/// The integrator the options name, on the given system (which must outlive it). Throws std::invalid_argument for
/// kIda, which integrates a DaeSystem (makeDaeIntegrator).
std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options, OdeSystem& system);
/// IDA on the given system (options.type must be kIda).
std::unique_ptr<DaeIntegrator> makeDaeIntegrator(const IntegratorOptions& options, DaeSystem& system);

}  // namespace lagrangian_sim
