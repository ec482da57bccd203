#include "contacts.h"

namespace lagrangian_sim
{
ContactTerms contactTerms(const Model& model, ModelWorkspace& workspace, const State& state, double t,
                          const Input& input)
{
  const int u = model.unilateralConstraintCount(), n = model.coordinateCount();
  ContactTerms c;
  c.f.resize(u);
  c.product.resize(u);
  c.restitution.resize(u);
  Eigen::MatrixXd g_column_major(u, n);
  model.unilateralConstraints(workspace, state.position.data(), state.velocity.data(), c.f.data(),
                              g_column_major.data(), c.product.data(), c.restitution.data());
  c.g = g_column_major;
  const Dynamics d = model.dynamics(state, t, input);
  c.mass = d.mass_matrix;
  c.free = d.acceleration;
  return c;
}

namespace
{
// For the rows S of `which` and a right side r (u entries, those of S read): the multipliers y_S solving
// (G_S M^-1 G_S^T) y_S = r_S, scattered into u entries (0 elsewhere), and the change M^-1 G_S^T y_S they make (n).
// Holding contacts, Newton's impacts and the projections onto the surfaces are each this one solve.
struct Correction
{
  Eigen::VectorXd multipliers;
  Eigen::VectorXd change;
};
Correction correction(const ContactTerms& terms, const std::vector<char>& which, const Eigen::VectorXd& right_side)
{
  const int u = static_cast<int>(terms.f.size()), n = static_cast<int>(terms.mass.rows());
  Correction out{Eigen::VectorXd::Zero(u), Eigen::VectorXd::Zero(n)};
  std::vector<int> s;
  for (int k = 0; k < u; ++k)
    if (which[k])
      s.push_back(k);
  if (s.empty())
    return out;
  const auto rows = static_cast<Eigen::Index>(s.size());
  Eigen::MatrixXd g(rows, n);
  Eigen::VectorXd r(rows);
  for (Eigen::Index i = 0; i < rows; ++i)
  {
    g.row(i) = terms.g.row(s[i]);
    r[i] = right_side[s[i]];
  }
  const Eigen::MatrixXd m_inverse_gt = Eigen::LDLT<Eigen::MatrixXd>(terms.mass).solve(g.transpose());
  const Eigen::VectorXd y = (g * m_inverse_gt).ldlt().solve(r);
  for (Eigen::Index i = 0; i < rows; ++i)
    out.multipliers[s[i]] = y[i];
  out.change = m_inverse_gt * y;
  return out;
}
}  // namespace

Eigen::VectorXd holdContacts(const ContactTerms& terms, const std::vector<char>& active, double* qdd)
{
  const Correction held = correction(terms, active, -(terms.g * terms.free + terms.product));
  Eigen::Map<Eigen::VectorXd>(qdd, terms.free.size()) = terms.free + held.change;
  return held.multipliers;
}

Eigen::VectorXd impact(const ContactTerms& terms, const Eigen::VectorXd& velocity, const std::vector<char>& hit,
                       const std::vector<char>& active, Eigen::VectorXd& impulses)
{
  // The normal velocities' jumps: -(1 + e) v- for a hit, -v- for a contact.
  const Eigen::VectorXd normal = terms.g * velocity;
  Eigen::VectorXd jump(normal.size());
  std::vector<char> involved(hit.size());
  for (Eigen::Index k = 0; k < normal.size(); ++k)
  {
    involved[k] = hit[k] || active[k];
    jump[k] = hit[k] ? -(1.0 + terms.restitution[k]) * normal[k] : -normal[k];
  }
  const Correction p = correction(terms, involved, jump);
  impulses = p.multipliers;
  return velocity + p.change;
}

Eigen::VectorXd ontoSurfaces(const ContactTerms& terms, const Eigen::VectorXd& q, const std::vector<char>& which)
{
  return q + correction(terms, which, -terms.f).change;
}

Eigen::VectorXd alongSurfaces(const ContactTerms& terms, const Eigen::VectorXd& qd, const std::vector<char>& which)
{
  return qd + correction(terms, which, -(terms.g * qd)).change;
}

}  // namespace lagrangian_sim
