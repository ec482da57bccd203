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

// The constructors take the context from 6.x on; SUNDIALS_CONTEXT is that last argument, or nothing before.
#if SUNDIALS_VERSION_MAJOR >= 6
#define SUNDIALS_CONTEXT , context_
#else
#define SUNDIALS_CONTEXT
#endif

N_Vector Context::newVector(int n)
{
  return N_VNew_Serial(n SUNDIALS_CONTEXT);
}

SUNMatrix Context::newDenseMatrix(int n)
{
  return SUNDenseMatrix(n, n SUNDIALS_CONTEXT);
}

SUNLinearSolver Context::newDenseSolver(N_Vector y, SUNMatrix a)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return SUNLinSol_Dense(y, a SUNDIALS_CONTEXT);
#else
  return SUNDenseLinearSolver(y, a);
#endif
}

void* Context::newCvode(bool bdf)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return CVodeCreate(bdf ? CV_BDF : CV_ADAMS SUNDIALS_CONTEXT);
#else
  return CVodeCreate(bdf ? CV_BDF : CV_ADAMS, bdf ? CV_NEWTON : CV_FUNCTIONAL);
#endif
}

NonlinearSolver Context::newFixedPointSolver([[maybe_unused]] N_Vector y)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return SUNNonlinSol_FixedPoint(y, 0 SUNDIALS_CONTEXT);
#else
  return nullptr;
#endif
}

void* Context::newIda()
{
#if SUNDIALS_VERSION_MAJOR >= 6
  return IDACreate(context_);
#else
  return IDACreate();
#endif
}
#undef SUNDIALS_CONTEXT

int cvodeSetNonlinearSolver([[maybe_unused]] void* mem, [[maybe_unused]] NonlinearSolver solver)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return CVodeSetNonlinearSolver(mem, solver);
#else
  return 0;
#endif
}

void freeNonlinearSolver(NonlinearSolver& solver)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  if (solver)
    SUNNonlinSolFree(solver);
#endif
  solver = nullptr;
}

// The direct-solver setters are CVDls*/IDADls* in 3.x, the generic CVode*/IDA* from 4.0.
int cvodeSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return CVodeSetLinearSolver(mem, solver, a);
#else
  return CVDlsSetLinearSolver(mem, solver, a);
#endif
}

int cvodeSetJacobian(void* mem,
                     int (*jacobian)(Real, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector))
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return CVodeSetJacFn(mem, jacobian);
#else
  return CVDlsSetJacFn(mem, jacobian);
#endif
}

int idaSetLinearSolver(void* mem, SUNLinearSolver solver, SUNMatrix a)
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return IDASetLinearSolver(mem, solver, a);
#else
  return IDADlsSetLinearSolver(mem, solver, a);
#endif
}

int idaSetJacobian(void* mem, int (*jacobian)(Real, Real, N_Vector, N_Vector, N_Vector, SUNMatrix, void*, N_Vector,
                                              N_Vector, N_Vector))
{
#if SUNDIALS_VERSION_MAJOR >= 4
  return IDASetJacFn(mem, jacobian);
#else
  return IDADlsSetJacFn(mem, jacobian);
#endif
}

}  // namespace sundials
}  // namespace lagrangian_sim
