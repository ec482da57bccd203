// The notes' non-uniqueness of the Lagrangian: L' = L + dG(q)/dt gives the same Euler-Lagrange equations
// (docs/errata.md item 8). WithGaugeTerm<System, G> is System with dG/dt added to L as its extraLagrangian, for any
// G(q) written as a function templated on the scalar type. dG/dt = (dG/dq) q' is itself obtained by a dual evaluation
// of G.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "oracle/dual.h"
#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
template <class System, class G>
struct WithGaugeTerm : System
{
  G gauge;  ///< G(q): callable as gauge(std::array<S, kDof>) -> S for every scalar type S

  WithGaugeTerm(const System& system, G g) : System(system), gauge(std::move(g)) {}

  template <class S>
  S extraLagrangian(const std::array<S, System::kDof>& q, const std::array<S, System::kDof>& qd, const S& /*t*/) const
  {
    using V = Dual<S, 1>;
    std::array<V, System::kDof> qv;
    for (int j = 0; j < System::kDof; ++j)
    {
      qv[j] = V(q[j]);
      qv[j].d[0] = qd[j];
    }
    return gauge(qv).d[0];
  }
};

/// The same frames and shapes as System: the gauge term changes L, not the bodies.
template <class System, class G>
struct SystemGeometry<WithGaugeTerm<System, G>>
{
  static std::vector<FrameInfo> frames(const WithGaugeTerm<System, G>& s) { return SystemGeometry<System>::frames(s); }
  static std::vector<VisualInfo> visuals(const WithGaugeTerm<System, G>& s, double density)
  {
    return SystemGeometry<System>::visuals(s, density);
  }
};

template <class System, class G>
WithGaugeTerm<System, G> withGaugeTerm(const System& system, G g)
{
  return WithGaugeTerm<System, G>(system, std::move(g));
}

}  // namespace lagrangian_sim
