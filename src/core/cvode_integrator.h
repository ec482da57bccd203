// SUNDIALS CVODE (6.x) behind the Integrator interface, as an RAII owner of every SUNDIALS object it creates.
// Private to the core library (users get it through makeIntegrator), so that SUNDIALS headers stay out of the
// installed interface.
#pragma once

#include <exception>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "lagrangian_sim/integrator.h"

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
  void advance(double t_out, Eigen::VectorXd& x) override;
  std::string name() const override;
  long rhsEvaluations() const override;

private:
  static int rhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int jacobianCallback(realtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data, N_Vector tmp1,
                              N_Vector tmp2, N_Vector tmp3);
  static void errorCallback(int error_code, const char* module, const char* function, char* msg, void* user_data);
  void check(int flag, const char* call) const;
  void release();

  IntegratorOptions options_;
  OdeSystem& system_;
  int n_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* cvode_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
  double t_ = 0.0;
  std::string last_error_;
  std::exception_ptr rhs_exception_;
};

}  // namespace lagrangian_sim
