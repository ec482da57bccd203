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
// The rows of G named by `rows`, and the indices.
std::vector<int> selected(const std::vector<char>& rows)
{
  std::vector<int> out;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k])
      out.push_back(static_cast<int>(k));
  return out;
}
}  // namespace

Eigen::VectorXd holdContacts(const ContactTerms& terms, const std::vector<char>& active, double* qdd)
{
  const int u = static_cast<int>(terms.f.size()), n = static_cast<int>(terms.free.size());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(u);
  Eigen::Map<Eigen::VectorXd> acceleration(qdd, n);
  acceleration = terms.free;
  const std::vector<int> a = selected(active);
  if (a.empty())
    return lambda;
  Eigen::MatrixXd g(a.size(), n);
  Eigen::VectorXd rate(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    g.row(static_cast<Eigen::Index>(i)) = terms.g.row(a[i]);
    rate[static_cast<Eigen::Index>(i)] = terms.g.row(a[i]).dot(terms.free) + terms.product[a[i]];
  }
  const Eigen::LDLT<Eigen::MatrixXd> mass(terms.mass);
  const Eigen::MatrixXd m_inverse_gt = mass.solve(g.transpose());
  const Eigen::VectorXd held = (g * m_inverse_gt).ldlt().solve(-rate);
  acceleration += m_inverse_gt * held;
  for (std::size_t i = 0; i < a.size(); ++i)
    lambda[a[i]] = held[static_cast<Eigen::Index>(i)];
  return lambda;
}

Eigen::VectorXd impact(const ContactTerms& terms, const Eigen::VectorXd& velocity, const std::vector<char>& hit,
                       const std::vector<char>& active, Eigen::VectorXd& impulses)
{
  const int u = static_cast<int>(terms.f.size()), n = static_cast<int>(velocity.size());
  impulses = Eigen::VectorXd::Zero(u);
  std::vector<char> involved(static_cast<std::size_t>(u));
  for (int k = 0; k < u; ++k)
    involved[k] = hit[k] || active[k];
  const std::vector<int> s = selected(involved);
  if (s.empty())
    return velocity;
  Eigen::MatrixXd g(s.size(), n);
  Eigen::VectorXd change(s.size());  // the normal velocities' jumps: -(1 + e) v- for a hit, -v- for a contact
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    const auto r = static_cast<Eigen::Index>(i);
    g.row(r) = terms.g.row(s[i]);
    const double normal = g.row(r).dot(velocity);
    change[r] = hit[s[i]] ? -(1.0 + terms.restitution[s[i]]) * normal : -normal;
  }
  const Eigen::LDLT<Eigen::MatrixXd> mass(terms.mass);
  const Eigen::MatrixXd m_inverse_gt = mass.solve(g.transpose());
  const Eigen::VectorXd p = (g * m_inverse_gt).ldlt().solve(change);
  for (std::size_t i = 0; i < s.size(); ++i)
    impulses[s[i]] = p[static_cast<Eigen::Index>(i)];
  return velocity + m_inverse_gt * p;
}

namespace
{
// x - M^-1 G_S^T (G_S M^-1 G_S^T)^-1 r_S for the rows S of `which`.
Eigen::VectorXd corrected(const ContactTerms& terms, const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                          const std::vector<char>& which)
{
  const std::vector<int> s = selected(which);
  if (s.empty())
    return x;
  Eigen::MatrixXd g(s.size(), x.size());
  Eigen::VectorXd r(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    g.row(static_cast<Eigen::Index>(i)) = terms.g.row(s[i]);
    r[static_cast<Eigen::Index>(i)] = residual[s[i]];
  }
  const Eigen::MatrixXd m_inverse_gt = Eigen::LDLT<Eigen::MatrixXd>(terms.mass).solve(g.transpose());
  return x - m_inverse_gt * (g * m_inverse_gt).ldlt().solve(r);
}
}  // namespace

Eigen::VectorXd ontoSurfaces(const ContactTerms& terms, const Eigen::VectorXd& q, const std::vector<char>& which)
{
  return corrected(terms, q, terms.f, which);
}

Eigen::VectorXd alongSurfaces(const ContactTerms& terms, const Eigen::VectorXd& qd, const std::vector<char>& which)
{
  return corrected(terms, qd, terms.g * qd, which);
}

}  // namespace lagrangian_sim
