#include "cvode_integrator.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace lagrangian_sim
{
namespace
{
// CVodeGetReturnFlagName returns a string the caller must free (CVODE's documentation, "Return flags", 3.1 to 7.x).
std::string returnFlagName(int flag)
{
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "unknown flag " + std::to_string(flag);
  std::free(name);
  return out;
}
}  // namespace

CvodeIntegrator::CvodeIntegrator(const IntegratorOptions& options, OdeSystem& system)
    : options_(options), system_(system), n_(system.dimension())
{
  // The options were validated where they entered, by makeIntegrator (this class is private to the core library).
  if (options_.type == IntegratorType::kRk4)
    throw std::logic_error("CvodeIntegrator: integrator type must be cvode_adams or cvode_bdf");
  y_ = context_.newVector(n_);
  const bool bdf = options_.type == IntegratorType::kCvodeBdf;
  cvode_ = context_.newCvode(bdf);
  if (!y_ || !cvode_)
  {
    release();
    throw IntegrationError("cvode: out of memory creating the solver");
  }
  N_VConst(0.0, y_);
  try
  {
    // Route SUNDIALS' messages into our exceptions instead of stderr: the library never prints.
    context_.captureCvodeErrors(cvode_);
    check(CVodeInit(cvode_, &CvodeIntegrator::rhsCallback, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
    check(CVodeSStolerances(cvode_, options_.rel_tol, options_.abs_tol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(cvode_, options_.max_steps), "CVodeSetMaxNumSteps");
    if (system_.eventCount() > 0)
    {
      check(CVodeRootInit(cvode_, system_.eventCount(), &CvodeIntegrator::eventCallback), "CVodeRootInit");
      events_found_.assign(static_cast<std::size_t>(system_.eventCount()), 0);
    }
    if (bdf)
    {
      // Newton iteration (CVODE's default nonlinear solver) on a dense direct linear solver with the exact Jacobian.
      matrix_ = context_.newDenseMatrix(n_);
      linear_solver_ = context_.newDenseSolver(y_, matrix_);
      if (!matrix_ || !linear_solver_)
        throw IntegrationError("cvode: out of memory creating the dense linear solver");
      check(sundials::cvodeSetLinearSolver(cvode_, linear_solver_, matrix_), "CVodeSetLinearSolver");
      check(sundials::cvodeSetJacobian(cvode_, &CvodeIntegrator::jacobianCallback), "CVodeSetJacFn");
    }
    else
    {
      // Adams methods are for non-stiff problems, where fixed-point iteration needs no Jacobian.
      nonlinear_solver_ = context_.newFixedPointSolver(y_);
      if (!nonlinear_solver_ && SUNDIALS_VERSION_MAJOR >= 4)
        throw IntegrationError("cvode: out of memory creating the fixed-point solver");
      check(sundials::cvodeSetNonlinearSolver(cvode_, nonlinear_solver_), "CVodeSetNonlinearSolver");
    }
  }
  catch (...)
  {
    release();
    throw;
  }
}

CvodeIntegrator::~CvodeIntegrator()
{
  release();
}

void CvodeIntegrator::release()
{
  if (cvode_)
    CVodeFree(&cvode_);
  if (linear_solver_)
    SUNLinSolFree(linear_solver_);
  sundials::freeNonlinearSolver(nonlinear_solver_);
  if (matrix_)
    SUNMatDestroy(matrix_);
  if (y_)
    N_VDestroy(y_);
  cvode_ = nullptr;
  linear_solver_ = nullptr;
  matrix_ = nullptr;
  y_ = nullptr;
}

std::string CvodeIntegrator::name() const
{
  return toString(options_.type);
}

long CvodeIntegrator::rhsEvaluations() const
{
  long n = 0;
  CVodeGetNumRhsEvals(cvode_, &n);
  return n;
}

void CvodeIntegrator::check(int flag, const char* call) const
{
  if (flag >= 0)
    return;
  std::ostringstream msg;
  msg << "cvode: " << call << " failed with " << returnFlagName(flag);
  if (!context_.lastError().empty())
    msg << ": " << context_.lastError();
  throw IntegrationError(msg.str());
}

void CvodeIntegrator::initialize(double t0, const Eigen::VectorXd& x0)
{
  if (x0.size() != n_)
    throw std::invalid_argument("cvode: initial state has " + std::to_string(x0.size()) + " entries, expected " +
                                std::to_string(n_));
  for (int i = 0; i < n_; ++i)
    NV_Ith_S(y_, i) = x0[i];
  context_.clearError();
  check(CVodeReInit(cvode_, t0, y_), "CVodeReInit");
  t_ = t0;
}

double CvodeIntegrator::advance(double t_out, Eigen::VectorXd& x)
{
  if (t_out < t_)
    throw IntegrationError("cvode: cannot advance backwards in time");
  std::fill(events_found_.begin(), events_found_.end(), 0);
  if (t_out > t_)
  {
    context_.clearError();
    rhs_exception_ = nullptr;
    sundials::Real t_reached = t_;
    const int flag = CVode(cvode_, t_out, y_, &t_reached, CV_NORMAL);
    if (flag < 0)
    {
      std::ostringstream msg;
      msg << "cvode: " << returnFlagName(flag) << " near t = " << t_reached << " s";
      if (!context_.lastError().empty())
        msg << ": " << context_.lastError();
      if (rhs_exception_)
      {
        try
        {
          std::rethrow_exception(rhs_exception_);
        }
        catch (const std::exception& e)
        {
          msg << " (right-hand side: " << e.what() << ")";
        }
      }
      throw IntegrationError(msg.str());
    }
    t_ = t_out;
    if (flag == CV_ROOT_RETURN)
    {
      t_ = t_reached;
      check(CVodeGetRootInfo(cvode_, events_found_.data()), "CVodeGetRootInfo");
    }
  }
  x.resize(n_);
  for (int i = 0; i < n_; ++i)
    x[i] = NV_Ith_S(y_, i);
  return t_;
}

int CvodeIntegrator::eventCallback(sundials::Real t, N_Vector y, sundials::Real* g, void* user_data)
{
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  try
  {
    self->system_.events(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  catch (...)
  {
    if (!self->rhs_exception_)
      self->rhs_exception_ = std::current_exception();
    return -1;  // unrecoverable: CVode returns CV_RTFUNC_FAIL
  }
}

int CvodeIntegrator::rhsCallback(sundials::Real t, N_Vector y, N_Vector ydot, void* user_data)
{
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  // Exceptions must not cross SUNDIALS' C frames: keep the first, tell CVODE whether a smaller step may help.
  try
  {
    self->system_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));  // finite, or it throws (OdeSystem)
    return 0;
  }
  catch (const std::domain_error&)
  {
    if (!self->rhs_exception_)
      self->rhs_exception_ = std::current_exception();
    return 1;
  }
  catch (...)
  {
    if (!self->rhs_exception_)
      self->rhs_exception_ = std::current_exception();
    return -1;
  }
}

int CvodeIntegrator::jacobianCallback(sundials::Real t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/)
{
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  try
  {
    // SUNDIALS dense matrices are column-major and contiguous, as jacobian() writes them.
    self->system_.jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(jac));
    return 0;
  }
  catch (const std::domain_error&)
  {
    return 1;
  }
  catch (...)
  {
    if (!self->rhs_exception_)
      self->rhs_exception_ = std::current_exception();
    return -1;
  }
}

}  // namespace lagrangian_sim
