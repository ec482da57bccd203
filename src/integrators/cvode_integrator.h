// SUNDIALS CVODE (3.1 to 7.x, through sundials_compat.h) behind the Integrator interface, as an RAII owner of every
// SUNDIALS object it creates. Private to the core library (users get it through makeIntegrator), so that SUNDIALS
// headers stay out of the installed interface.
#pragma once

#include <exception>
#include <string>

#include "lagrangian_sim/integrators/integrator.h"
#include "sundials_compat.h"

namespace lagrangian_sim
{
class CvodeIntegrator final : public Integrator
{
public:
  /// options: validated (makeIntegrator), with type kCvodeAdams or kCvodeBdf. Throws IntegrationError if SUNDIALS
  /// cannot be set up.
  CvodeIntegrator(const IntegratorOptions& options, OdeSystem& system);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void initialize(double t0, const Eigen::VectorXd& x0) override;
  double advance(double t_out, Eigen::VectorXd& x) override;
  std::string name() const override;
  long rhsEvaluations() const override;

private:
  static int rhsCallback(sundials::Real t, N_Vector y, N_Vector ydot, void* user_data);
  static int eventCallback(sundials::Real t, N_Vector y, sundials::Real* g, void* user_data);
  static int jacobianCallback(sundials::Real t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data, N_Vector tmp1,
                              N_Vector tmp2, N_Vector tmp3);
  void check(int flag, const char* call) const;
  void release();

  IntegratorOptions options_;
  OdeSystem& system_;
  int n_;
  sundials::Context context_;  // made before and freed after every SUNDIALS object below
  N_Vector y_ = nullptr;
  void* cvode_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  sundials::NonlinearSolver nonlinear_solver_ = nullptr;
  double t_ = 0.0;
  std::exception_ptr rhs_exception_;
};

}  // namespace lagrangian_sim
