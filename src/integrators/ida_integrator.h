// SUNDIALS IDA (3.1 to 7.x, through sundials_compat.h) behind the DaeIntegrator interface, as an RAII owner of every
// SUNDIALS object it creates: variable-order BDF on F(t, y, y') = 0 with Newton iteration on a dense direct linear
// solver and the caller's exact Jacobian. The algebraic entries (the multipliers) are left out of the error test, as an
// index-2 form needs (IDASetSuppressAlg). Private to the core library, like the CVODE integrator.
#pragma once

#include <exception>
#include <string>

#include "lagrangian_sim/integrators/integrator.h"
#include "sundials_compat.h"

namespace lagrangian_sim
{
class IdaIntegrator final : public DaeIntegrator
{
public:
  /// options: validated (makeDaeIntegrator). Throws IntegrationError if SUNDIALS cannot be set up.
  IdaIntegrator(const IntegratorOptions& options, DaeSystem& system);
  ~IdaIntegrator() override;
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  void initialize(double t0, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0) override;
  double advance(double t_out, Eigen::VectorXd& y) override;
  std::string name() const override { return "ida"; }
  /// Absolute tolerance of the algebraic entries (the multipliers, N or N s) in Newton's convergence test.
  static constexpr double kMultiplierTolerance = 1e-6;
  long residualEvaluations() const override;

private:
  static int residualCallback(sundials::Real t, N_Vector y, N_Vector yp, N_Vector r, void* user_data);
  static int eventCallback(sundials::Real t, N_Vector y, N_Vector yp, sundials::Real* g, void* user_data);
  static int jacobianCallback(sundials::Real t, sundials::Real cj, N_Vector y, N_Vector yp, N_Vector r, SUNMatrix jac,
                              void* user_data, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  void check(int flag, const char* call) const;
  void release();

  IntegratorOptions options_;
  DaeSystem& system_;
  int n_;
  sundials::Context context_;  // made before and freed after every SUNDIALS object below
  N_Vector y_ = nullptr;
  N_Vector yp_ = nullptr;
  N_Vector id_ = nullptr;
  N_Vector abs_tol_ = nullptr;
  void* ida_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  double t_ = 0.0;
  std::exception_ptr residual_exception_;
};

}  // namespace lagrangian_sim
