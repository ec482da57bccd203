#include "ida_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace lagrangian_sim
{
namespace
{
// IDAGetReturnFlagName returns a string the caller must free (IDA's documentation, "Return flags", 3.1 to 7.x).
std::string returnFlagName(int flag)
{
  char* name = IDAGetReturnFlagName(flag);
  std::string out = name ? name : "unknown flag " + std::to_string(flag);
  std::free(name);
  return out;
}
}  // namespace

IdaIntegrator::IdaIntegrator(const IntegratorOptions& options, DaeSystem& system)
    : options_(options), system_(system), n_(system.dimension())
{
  y_ = context_.newVector(n_);
  yp_ = context_.newVector(n_);
  id_ = context_.newVector(n_);
  ida_ = context_.newIda();
  if (!y_ || !yp_ || !id_ || !ida_)
  {
    release();
    throw IntegrationError("ida: out of memory creating the solver");
  }
  N_VConst(0.0, y_);
  N_VConst(0.0, yp_);
  system_.differentialEntries(N_VGetArrayPointer(id_));
  try
  {
    context_.captureIdaErrors(ida_);
    check(IDAInit(ida_, &IdaIntegrator::residualCallback, 0.0, y_, yp_), "IDAInit");
    check(IDASetUserData(ida_, this), "IDASetUserData");
    // The multipliers are left out of the error test, but not out of Newton's convergence test, which weighs every
    // entry with 1 / (rel_tol |y_i| + abs_tol); in an index-2 form their corrections scale like 1 / h, and at the
    // states' abs_tol on them the iteration stalls at small h. They get kMultiplierTolerance (measured: the motion
    // and the constraint forces are no less accurate for it).
    abs_tol_ = context_.newVector(n_);
    if (!abs_tol_)
      throw IntegrationError("ida: out of memory creating the tolerances");
    for (int i = 0; i < n_; ++i)
      NV_Ith_S(abs_tol_, i) =
          NV_Ith_S(id_, i) == 1.0 ? options_.abs_tol : std::max(options_.abs_tol, kMultiplierTolerance);
    check(IDASVtolerances(ida_, options_.rel_tol, abs_tol_), "IDASVtolerances");
    check(IDASetMaxNumSteps(ida_, options_.max_steps), "IDASetMaxNumSteps");
    if (system_.eventCount() > 0)
    {
      check(IDARootInit(ida_, system_.eventCount(), &IdaIntegrator::eventCallback), "IDARootInit");
      events_found_.assign(static_cast<std::size_t>(system_.eventCount()), 0);
    }
    check(IDASetId(ida_, id_), "IDASetId");
    check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    // IDA's own first step comes from |y'0| and the tolerances, and at 1e-12 with a moving start it is ~1e-13 s,
    // where the index-2 Newton matrix (entries ~ 1 / h^2 against ~ 1) is too ill-conditioned to converge, so the step
    // shrinks until it fails. Start instead where first-order BDF's local error h^2 |y''| / 2 is about the tolerance.
    check(IDASetInitStep(ida_, std::min(1e-3, std::sqrt(options_.rel_tol))), "IDASetInitStep");
    matrix_ = context_.newDenseMatrix(n_);
    linear_solver_ = context_.newDenseSolver(y_, matrix_);
    if (!matrix_ || !linear_solver_)
      throw IntegrationError("ida: out of memory creating the dense linear solver");
    check(sundials::idaSetLinearSolver(ida_, linear_solver_, matrix_), "IDASetLinearSolver");
    check(sundials::idaSetJacobian(ida_, &IdaIntegrator::jacobianCallback), "IDASetJacFn");
  }
  catch (...)
  {
    release();
    throw;
  }
}

IdaIntegrator::~IdaIntegrator()
{
  release();
}

void IdaIntegrator::release()
{
  if (ida_)
    IDAFree(&ida_);
  if (linear_solver_)
    SUNLinSolFree(linear_solver_);
  if (matrix_)
    SUNMatDestroy(matrix_);
  for (N_Vector* v : {&y_, &yp_, &id_, &abs_tol_})
    if (*v)
    {
      N_VDestroy(*v);
      *v = nullptr;
    }
  ida_ = nullptr;
  linear_solver_ = nullptr;
  matrix_ = nullptr;
}

long IdaIntegrator::residualEvaluations() const
{
  long n = 0;
  IDAGetNumResEvals(ida_, &n);
  return n;
}

void IdaIntegrator::check(int flag, const char* call) const
{
  if (flag >= 0)
    return;
  std::ostringstream msg;
  msg << "ida: " << call << " failed with " << returnFlagName(flag);
  if (!context_.lastError().empty())
    msg << ": " << context_.lastError();
  throw IntegrationError(msg.str());
}

void IdaIntegrator::initialize(double t0, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0)
{
  if (y0.size() != n_ || yp0.size() != n_)
    throw std::invalid_argument("ida: initial values have " + std::to_string(y0.size()) + " and " +
                                std::to_string(yp0.size()) + " entries, expected " + std::to_string(n_));
  for (int i = 0; i < n_; ++i)
  {
    NV_Ith_S(y_, i) = y0[i];
    NV_Ith_S(yp_, i) = yp0[i];
  }
  context_.clearError();
  check(IDAReInit(ida_, t0, y_, yp_), "IDAReInit");
  t_ = t0;
}

double IdaIntegrator::advance(double t_out, Eigen::VectorXd& y)
{
  if (t_out < t_)
    throw IntegrationError("ida: cannot advance backwards in time");
  std::fill(events_found_.begin(), events_found_.end(), 0);
  if (t_out > t_)
  {
    context_.clearError();
    residual_exception_ = nullptr;
    sundials::Real t_reached = t_;
    const int flag = IDASolve(ida_, t_out, &t_reached, y_, yp_, IDA_NORMAL);
    if (flag < 0)
    {
      std::ostringstream msg;
      msg << "ida: " << returnFlagName(flag) << " near t = " << t_reached << " s";
      if (!context_.lastError().empty())
        msg << ": " << context_.lastError();
      if (residual_exception_)
      {
        try
        {
          std::rethrow_exception(residual_exception_);
        }
        catch (const std::exception& e)
        {
          msg << " (residual: " << e.what() << ")";
        }
      }
      throw IntegrationError(msg.str());
    }
    t_ = t_out;
    if (flag == IDA_ROOT_RETURN)
    {
      t_ = t_reached;
      check(IDAGetRootInfo(ida_, events_found_.data()), "IDAGetRootInfo");
    }
  }
  y.resize(n_);
  for (int i = 0; i < n_; ++i)
    y[i] = NV_Ith_S(y_, i);
  return t_;
}

int IdaIntegrator::eventCallback(sundials::Real t, N_Vector y, N_Vector yp, sundials::Real* g, void* user_data)
{
  auto* self = static_cast<IdaIntegrator*>(user_data);
  try
  {
    self->system_.events(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), g);
    return 0;
  }
  catch (...)
  {
    if (!self->residual_exception_)
      self->residual_exception_ = std::current_exception();
    return -1;  // unrecoverable: IDASolve returns IDA_RTFUNC_FAIL
  }
}

int IdaIntegrator::residualCallback(sundials::Real t, N_Vector y, N_Vector yp, N_Vector r, void* user_data)
{
  auto* self = static_cast<IdaIntegrator*>(user_data);
  // Exceptions must not cross SUNDIALS' C frames: keep the first, tell IDA whether a smaller step may help.
  try
  {
    self->system_.residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), N_VGetArrayPointer(r));
    return 0;
  }
  catch (const std::domain_error&)
  {
    if (!self->residual_exception_)
      self->residual_exception_ = std::current_exception();
    return 1;
  }
  catch (...)
  {
    if (!self->residual_exception_)
      self->residual_exception_ = std::current_exception();
    return -1;
  }
}

int IdaIntegrator::jacobianCallback(sundials::Real t, sundials::Real cj, N_Vector y, N_Vector yp, N_Vector /*r*/,
                                    SUNMatrix jac, void* user_data, N_Vector /*tmp1*/, N_Vector /*tmp2*/,
                                    N_Vector /*tmp3*/)
{
  auto* self = static_cast<IdaIntegrator*>(user_data);
  try
  {
    self->system_.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, SUNDenseMatrix_Data(jac));
    return 0;
  }
  catch (const std::domain_error&)
  {
    return 1;
  }
  catch (...)
  {
    if (!self->residual_exception_)
      self->residual_exception_ = std::current_exception();
    return -1;
  }
}

}  // namespace lagrangian_sim
