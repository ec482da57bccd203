// What differs between the SUNDIALS versions ROS 1 users have (3.1 on Ubuntu 20.04 and Noetic, 5.7 on 22.04, 6.4 on
// Debian 12 and Ubuntu 24.04, 7.1 on Debian 13), in one place, keyed on SUNDIALS_VERSION_MAJOR, so that the CVODE and
// IDA integrators read the same on every version:
//   3.x: no SUNContext, CVodeCreate(lmm, iter) with fixed-point iteration chosen there (no SUNNonlinearSolver),
//        SUNDenseLinearSolver and the CVDls/IDADls setters;
//   4.x, 5.x: SUNLinSol_Dense, CVodeSetLinearSolver, SUNNonlinSol_FixedPoint; still no context;
//   6.x: every constructor takes a SUNContext (SUNContext_Create(NULL, ...));
//   7.x: realtype is sunrealtype, SUNContext_Create takes a SUNComm (SUN_COMM_NULL), and the solvers' error messages
//        go to the context's handlers instead of CVodeSetErrHandlerFn / IDASetErrHandlerFn.
// Private to the core library, like the integrators.
#pragma once

#include <string>

#include <cvode/cvode.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR < 3 || SUNDIALS_VERSION_MAJOR > 7
#error "lagrangian_sim needs SUNDIALS 3.1 to 7.x"
#endif

#if SUNDIALS_VERSION_MAJOR >= 4
#include <cvode/cvode_ls.h>
#include <ida/ida_ls.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#else
#include <cvode/cvode_direct.h>
#include <ida/ida_direct.h>
#endif
#if SUNDIALS_VERSION_MAJOR >= 6
#include <sundials/sundials_context.h>
#endif

namespace lagrangian_sim
{
namespace sundials
{
#if SUNDIALS_VERSION_MAJOR >= 7
using Real = sunrealtype;
#else
using Real = realtype;
#endif

#if SUNDIALS_VERSION_MAJOR >= 4
using NonlinearSolver = SUNNonlinearSolver;
#else
using NonlinearSolver = void*;  // 3.x has none: CVODE's functional iteration is chosen when it is created
#endif

/// The SUNDIALS version the library was compiled against, "6.4.1".
inline std::string version()
{
  return SUNDIALS_VERSION;
}

/// What one solver needs from its surroundings: the SUNContext (6.x and later; nothing before) and the last error
/// message the solver reported, which goes into our exceptions instead of to stderr. Owned by the integrator, created
/// before and freed after every SUNDIALS object it makes.
class Context
{
public:
  /// Throws std::runtime_error if SUNDIALS cannot make a context.
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// Routes the messages of the CVODE or IDA memory block `mem` to lastError().
  void captureCvodeErrors(void* mem);
  void captureIdaErrors(void* mem);
  const std::string& lastError() const { return last_error_; }
  void clearError() { last_error_.clear(); }

  N_Vector newVector(int n);
  SUNMatrix newDenseMatrix(int n);
  SUNLinearSolver newDenseSolver(N_Vector y, SUNMatrix a);
  /// CVODE with the Adams or BDF method; for BDF, Newton iteration on a linear solver set with cvodeSetLinearSolver.
  void* newCvode(bool bdf);
  /// Fixed-point iteration for Adams (null on 3.x, where newCvode chose it already).
  NonlinearSolver newFixedPointSolver(N_Vector y);
  void* newIda();

private:
  static void onMessage(Context& self, const char* function, const char* message);
#if SUNDIALS_VERSION_MAJOR >= 7
  static void errorHandler(int line, const char* function, const char* file, const char* message, SUNErrCode code,
                           void* user_data, SUNContext context);
#else
  static void errorHandler(int code, const char* module, const char* function, char* message, void* user_data);
#endif
#if SUNDIALS_VERSION_MAJOR >= 6
  SUNContext context_ = nullptr;
#endif
  std::string last_error_;
};

/// A non-nullptr solver attached to CVODE (CVodeSetNonlinearSolver; nothing to do on 3.x). Returns the flag.
int cvodeSetNonlinearSolver(void* mem, NonlinearSolver solver);
void freeNonlinearSolver(NonlinearSolver& solver);
/// The dense linear solver and the Jacobian (CVodeSetLinearSolver / CVDlsSetLinearSolver, ...). Return the flag.
int cvodeSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a);
int cvodeSetJacobian(void* mem,
                     int (*jacobian)(Real, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector));
int idaSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a);
int idaSetJacobian(void* mem, int (*jacobian)(Real, Real, N_Vector, N_Vector, N_Vector, SUNMatrix, void*, N_Vector,
                                              N_Vector, N_Vector));

}  // namespace sundials
}  // namespace lagrangian_sim
