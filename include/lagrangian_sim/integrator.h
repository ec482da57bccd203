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
  /// recoverable by a smaller step). Simulation::rhs enforces it, naming the input that made f overflow.
  virtual void rhs(double t, const double* x, double* xdot) = 0;
  /// df/dx, column-major dimension() x dimension().
  virtual void jacobian(double t, const double* x, double* jacobian) = 0;
};

enum class IntegratorType
{
  kCvodeAdams,  ///< CVODE, variable-order Adams-Moulton with fixed-point iteration (non-stiff)
  kCvodeBdf,    ///< CVODE, BDF with Newton iteration and a dense direct linear solver on the AD Jacobian (stiff)
  kRk4,         ///< classic fourth-order Runge-Kutta with a fixed step (a baseline, no error control)
};

/// "cvode_adams", "cvode_bdf" or "rk4"; throws std::invalid_argument naming the parameter otherwise.
IntegratorType parseIntegratorType(const std::string& name);
const char* toString(IntegratorType type);
/// The accepted names, for messages: "'cvode_adams', 'cvode_bdf' or 'rk4'".
const char* integratorTypeNames();

struct IntegratorOptions
{
  IntegratorType type = IntegratorType::kCvodeAdams;
  // Defaults chosen by measurement: at 1e-12 the energy of every system drifts by under 1e-9 relative over 100 s
  // (1e-10 lets the spring pendulum drift 1e-7), for about 30 % more right-hand-side evaluations than at 1e-10.
  double rel_tol = 1e-12;   ///< CVODE relative tolerance, dimensionless
  double abs_tol = 1e-12;   ///< CVODE absolute tolerance, in the SI unit of each state entry
  double rk4_step = 1e-4;   ///< RK4 step, s (shortened so that every output time is hit exactly)
  long max_steps = 500000;  ///< CVODE internal steps allowed in one advance()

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
  /// Advances to t_out >= the current time and writes x(t_out). Throws IntegrationError; the integrator must then be
  /// initialize()d again.
  virtual void advance(double t_out, Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
  /// Right-hand-side evaluations since construction (a cost measure for benchmarks).
  virtual long rhsEvaluations() const = 0;
};

/// The integrator the options name, on the given system (which must outlive it).
std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options, OdeSystem& system);

}  // namespace lagrangian_sim
