#include "sundials_compat.h"

#include <stdexcept>

namespace lagrangian_sim
{
namespace sundials
{
Context::Context()
{
#if SUNDIALS_VERSION_MAJOR >= 7
  if (SUNContext_Create(SUN_COMM_NULL, &context_) != 0)
    throw std::runtime_error("SUNContext_Create failed");
  // Every handler on the context's stack is called: the default one prints to stderr, so it goes.
  SUNContext_ClearErrHandlers(context_);
  SUNContext_PushErrHandler(context_, &Context::errorHandler, this);
#elif SUNDIALS_VERSION_MAJOR >= 6
  if (SUNContext_Create(nullptr, &context_) != 0)
    throw std::runtime_error("SUNContext_Create failed");
#endif
}

Context::~Context()
{
#if SUNDIALS_VERSION_MAJOR >= 6
  if (context_)
    SUNContext_Free(&context_);
#endif
}

void Context::onMessage(Context& self, const char* function, const char* message)
{
  self.last_error_ = std::string(function ? function : "") + ": " + (message ? message : "");
}

#if SUNDIALS_VERSION_MAJOR >= 7
void Context::errorHandler(int /*line*/, const char* function, const char* /*file*/, const char* message,
                           SUNErrCode /*code*/, void* user_data, SUNContext /*context*/)
{
  onMessage(*static_cast<Context*>(user_data), function, message);
}

void Context::captureCvodeErrors(void* /*mem*/) {}

void Context::captureIdaErrors(void* /*mem*/) {}
#else
void Context::errorHandler(int /*code*/, const char* /*module*/, const char* function, char* message, void* user_data)
{
  onMessage(*static_cast<Context*>(user_data), function, message);
}

void Context::captureCvodeErrors(void* mem)
{
  CVodeSetErrHandlerFn(mem, &Context::errorHandler, this);
}

void Context::captureIdaErrors(void* mem)
{
  IDASetErrHandlerFn(mem, &Context::errorHandler, this);
}
#endif

#if SUNDIALS_VERSION_MAJOR >= 6
N_Vector Context::newVector(int n)
{
  return N_VNew_Serial(n, context_);
}

SUNMatrix Context::newDenseMatrix(int n)
{
  return SUNDenseMatrix(n, n, context_);
}

SUNLinearSolver Context::newDenseSolver(N_Vector y, SUNMatrix a)
{
  return SUNLinSol_Dense(y, a, context_);
}

void* Context::newCvode(bool bdf)
{
  return CVodeCreate(bdf ? CV_BDF : CV_ADAMS, context_);
}

NonlinearSolver Context::newFixedPointSolver(N_Vector y)
{
  return SUNNonlinSol_FixedPoint(y, 0, context_);
}

void* Context::newIda()
{
  return IDACreate(context_);
}
#else
N_Vector Context::newVector(int n)
{
  return N_VNew_Serial(n);
}

SUNMatrix Context::newDenseMatrix(int n)
{
  return SUNDenseMatrix(n, n);
}

void* Context::newIda()
{
  return IDACreate();
}
#if SUNDIALS_VERSION_MAJOR >= 4
SUNLinearSolver Context::newDenseSolver(N_Vector y, SUNMatrix a)
{
  return SUNLinSol_Dense(y, a);
}

void* Context::newCvode(bool bdf)
{
  return CVodeCreate(bdf ? CV_BDF : CV_ADAMS);
}

NonlinearSolver Context::newFixedPointSolver(N_Vector y)
{
  return SUNNonlinSol_FixedPoint(y, 0);
}
#else
SUNLinearSolver Context::newDenseSolver(N_Vector y, SUNMatrix a)
{
  return SUNDenseLinearSolver(y, a);
}

void* Context::newCvode(bool bdf)
{
  return CVodeCreate(bdf ? CV_BDF : CV_ADAMS, bdf ? CV_NEWTON : CV_FUNCTIONAL);
}

NonlinearSolver Context::newFixedPointSolver(N_Vector /*y*/)
{
  return nullptr;
}
#endif
#endif

#if SUNDIALS_VERSION_MAJOR >= 4
int cvodeSetNonlinearSolver(void* mem, NonlinearSolver solver)
{
  return CVodeSetNonlinearSolver(mem, solver);
}

void freeNonlinearSolver(NonlinearSolver& solver)
{
  if (solver)
    SUNNonlinSolFree(solver);
  solver = nullptr;
}

int cvodeSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
  return CVodeSetLinearSolver(mem, solver, a);
}

int cvodeSetJacobian(void* mem,
                     int (*jacobian)(Real, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector))
{
  return CVodeSetJacFn(mem, jacobian);
}

int idaSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
  return IDASetLinearSolver(mem, solver, a);
}

int idaSetJacobian(void* mem, int (*jacobian)(Real, Real, N_Vector, N_Vector, N_Vector, SUNMatrix, void*, N_Vector,
                                              N_Vector, N_Vector))
{
  return IDASetJacFn(mem, jacobian);
}
#else
int cvodeSetNonlinearSolver(void* /*mem*/, NonlinearSolver /*solver*/)
{
  return 0;
}

void freeNonlinearSolver(NonlinearSolver& solver)
{
  solver = nullptr;
}

int cvodeSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
  return CVDlsSetLinearSolver(mem, solver, a);
}

int cvodeSetJacobian(void* mem,
                     int (*jacobian)(Real, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector))
{
  return CVDlsSetJacFn(mem, jacobian);
}

int idaSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
  return IDADlsSetLinearSolver(mem, solver, a);
}

int idaSetJacobian(void* mem, int (*jacobian)(Real, Real, N_Vector, N_Vector, N_Vector, SUNMatrix, void*, N_Vector,
                                              N_Vector, N_Vector))
{
  return IDADlsSetJacFn(mem, jacobian);
}
#endif

}  // namespace sundials
}  // namespace lagrangian_sim
