// A kinematic tree's equations by Featherstone's recursions in each link's own coordinates, where a joint's axis is
// a constant: the recursive Newton-Euler algorithm (tau = M q'' + h), the composite-rigid-body algorithm (M), the
// articulated-body algorithm (q'' in O(n) without forming M), and T link by link. Spatial vectors are (angular,
// linear) pairs; a motion vector's linear part is the velocity of the point at the frame's origin, a force's
// angular part the moment about it. Templated on the scalar, so that a trace on a tape (tape.h) folds every zero a
// joint's axis or a point mass leaves. Plain C++, in the core.
#pragma once

#include <array>
#include <vector>

#include "lagrangian_sim/model/kinematic_tree.h"

namespace lagrangian_sim
{
template <class S>
struct SpatialVector
{
  Vector3<S> angular, linear;
};

/// A spatial inertia (6 x 6, symmetric: angular rows first), about a frame's origin.
template <class S>
using SpatialInertia = std::array<S, 36>;

/// The coordinate transform from a link's parent to the link: E (parent axes to the link's, row-major) and r (the
/// link's origin in the parent's coordinates).
template <class S>
struct LinkTransform
{
  Matrix3<S> rotation;
  Vector3<S> translation;
};

namespace tree_detail
{
template <class S>
Vector3<S> transposeTimes(const Matrix3<S>& e, const Vector3<S>& v)
{
  return {e[0] * v[0] + e[3] * v[1] + e[6] * v[2], e[1] * v[0] + e[4] * v[1] + e[7] * v[2],
          e[2] * v[0] + e[5] * v[1] + e[8] * v[2]};
}
template <class S>
SpatialVector<S> plus(const SpatialVector<S>& a, const SpatialVector<S>& b)
{
  return {plus(a.angular, b.angular), plus(a.linear, b.linear)};
}
/// X m: a motion vector in the parent's coordinates to the link's.
template <class S>
SpatialVector<S> motionToChild(const LinkTransform<S>& x, const SpatialVector<S>& m)
{
  return {rotate(x.rotation, m.angular), rotate(x.rotation, minus(m.linear, cross(x.translation, m.angular)))};
}
/// X^T f: a force in the link's coordinates to the parent's.
template <class S>
SpatialVector<S> forceToParent(const LinkTransform<S>& x, const SpatialVector<S>& f)
{
  const Vector3<S> linear = transposeTimes(x.rotation, f.linear);
  return {plus(transposeTimes(x.rotation, f.angular), cross(x.translation, linear)), linear};
}
/// m x n (motion cross motion).
template <class S>
SpatialVector<S> crossMotion(const SpatialVector<S>& m, const SpatialVector<S>& n)
{
  return {cross(m.angular, n.angular), plus(cross(m.angular, n.linear), cross(m.linear, n.angular))};
}
/// m x* f (motion cross force).
template <class S>
SpatialVector<S> crossForce(const SpatialVector<S>& m, const SpatialVector<S>& f)
{
  return {plus(cross(m.angular, f.angular), cross(m.linear, f.linear)), cross(m.angular, f.linear)};
}
template <class S>
S dot(const SpatialVector<S>& m, const SpatialVector<S>& f)
{
  return dot(m.angular, f.angular) + dot(m.linear, f.linear);
}
template <class S>
SpatialVector<S> times(const SpatialInertia<S>& i, const SpatialVector<S>& m)
{
  const S in[6] = {m.angular[0], m.angular[1], m.angular[2], m.linear[0], m.linear[1], m.linear[2]};
  S out[6];
  for (int r = 0; r < 6; ++r)
  {
    out[r] = S(0.0);
    for (int c = 0; c < 6; ++c)
      out[r] = out[r] + i[6 * r + c] * in[c];
  }
  return {{out[0], out[1], out[2]}, {out[3], out[4], out[5]}};
}
/// The joint's motion subspace S (a constant in the link's coordinates) times a rate.
template <class S>
SpatialVector<S> jointMotion(const TreeLink& link, const S& rate)
{
  const Vector3<S> zero{S(0.0), S(0.0), S(0.0)};
  const Vector3<S> along = times(rate, constant<S>(link.axis));
  return link.type == TreeLink::Joint::kRevolute ? SpatialVector<S>{along, zero} : SpatialVector<S>{zero, along};
}
/// S^T f: the part of a force the joint transmits.
template <class S>
S jointComponent(const TreeLink& link, const SpatialVector<S>& f)
{
  return dot(constant<S>(link.axis), link.type == TreeLink::Joint::kRevolute ? f.angular : f.linear);
}
/// The joint's motion subspace S as an index of the spatial vector (0 to 2 a turn about x, y, z; 3 to 5 a slide along
/// them) where it is a unit coordinate axis, else -1.
inline int coordinateAxis(const TreeLink& link)
{
  const int k = tree_detail::unitAxis(link.axis);
  return k < 0 ? -1 : link.type == TreeLink::Joint::kRevolute ? k : 3 + k;
}

/// Row-major 3 x 3 blocks of a 6 x 6 matrix.
template <class S>
Matrix3<S> block(const std::array<S, 36>& m, int row, int column)
{
  Matrix3<S> b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      b[3 * i + j] = m[6 * (row + i) + column + j];
  return b;
}
template <class S>
Matrix3<S> times(const Matrix3<S>& a, const Matrix3<S>& b)
{
  Matrix3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return out;
}
/// E^T M E.
template <class S>
Matrix3<S> congruence(const Matrix3<S>& e, const Matrix3<S>& m)
{
  const Matrix3<S> me = times(m, e);
  Matrix3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] = e[i] * me[j] + e[3 + i] * me[3 + j] + e[6 + i] * me[6 + j];
  return out;
}
/// [r]x M (each column of M crossed with r), and M [r]x.
template <class S>
Matrix3<S> crossTimes(const Vector3<S>& r, const Matrix3<S>& m)
{
  Matrix3<S> out;
  for (int j = 0; j < 3; ++j)
  {
    const Vector3<S> c = cross(r, Vector3<S>{m[j], m[3 + j], m[6 + j]});
    for (int i = 0; i < 3; ++i)
      out[3 * i + j] = c[i];
  }
  return out;
}
template <class S>
Matrix3<S> timesCross(const Matrix3<S>& m, const Vector3<S>& r)
{
  Matrix3<S> out;  // row i of M [r]x is -(r x row i) = row i x r
  for (int i = 0; i < 3; ++i)
  {
    const Vector3<S> c = cross(Vector3<S>{m[3 * i], m[3 * i + 1], m[3 * i + 2]}, r);
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] = c[j];
  }
  return out;
}
/// X^T I X: a link's inertia (its coordinates) about the parent's origin, in the parent's coordinates. With
/// I = [A B; B^T C] and X = diag(E, E) [1 0; -[r]x 1], block by block: A' = E^T A E, B' = E^T B E, C' = E^T C E,
/// then [A' + [r]x B'^T - (B' + [r]x C') [r]x, B' + [r]x C'; (..)^T, C'] (a third of the full product's work).
template <class S>
SpatialInertia<S> inertiaToParent(const LinkTransform<S>& x, const SpatialInertia<S>& i)
{
  const Matrix3<S> a = congruence(x.rotation, block(i, 0, 0)), b = congruence(x.rotation, block(i, 0, 3)),
                   c = congruence(x.rotation, block(i, 3, 3));
  const Vector3<S>& r = x.translation;
  Matrix3<S> bt;
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q)
      bt[3 * p + q] = b[3 * q + p];
  Matrix3<S> w = crossTimes(r, c);
  for (int k = 0; k < 9; ++k)
    w[k] = b[k] + w[k];
  const Matrix3<S> rbt = crossTimes(r, bt), wr = timesCross(w, r);
  SpatialInertia<S> out;
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q)
    {
      // The upper triangle of the top-left block, mirrored: symmetric to the bit.
      if (q >= p)
        out[6 * p + q] = out[6 * q + p] = a[3 * p + q] + rbt[3 * p + q] - wr[3 * p + q];
      out[6 * p + q + 3] = out[6 * (q + 3) + p] = w[3 * p + q];
      if (q >= p)
        out[6 * (p + 3) + q + 3] = out[6 * (q + 3) + p + 3] = c[3 * p + q];
    }
  return out;
}
template <class S>
void addTo(SpatialInertia<S>& a, const SpatialInertia<S>& b)
{
  for (int k = 0; k < 36; ++k)
    a[k] = a[k] + b[k];
}
}  // namespace tree_detail

/// Each link's transform from its parent's coordinates (the world's for a root) at q.
template <class S>
std::vector<LinkTransform<S>> linkTransforms(const KinematicTree& tree, const S* q)
{
  using namespace tree_detail;
  std::vector<LinkTransform<S>> x(tree.links.size());
  for (std::size_t i = 0; i < tree.links.size(); ++i)
  {
    const TreeLink& link = tree.links[i];
    Matrix3<S> axes;  // the link's axes in the parent's: O turn(q), or O for a slide
    for (int k = 0; k < 9; ++k)
      axes[k] = S(link.origin_rotation[k]);
    Vector3<S> r = constant<S>(link.origin_translation);
    if (link.type == TreeLink::Joint::kRevolute)
      axes = product(axes, turn(link.axis, q[i]));
    else
      r = plus(r, times(q[i], rotate(link.origin_rotation, constant<S>(link.axis))));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        x[i].rotation[3 * a + b] = axes[3 * b + a];
    x[i].translation = r;
  }
  return x;
}

/// A link's spatial inertia about its frame's origin, in its coordinates.
template <class S>
SpatialInertia<S> linkInertia(const TreeLink& link)
{
  const double m = link.mass;
  const auto& c = link.center;
  const auto& i = link.inertia;
  // I_o = I_c + m ([c]x [c]x^T), m [c]x; m [c]x^T, m 1
  const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const double ic[9] = {i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]};
  const double cx[9] = {0.0, -c[2], c[1], c[2], 0.0, -c[0], -c[1], c[0], 0.0};
  SpatialInertia<S> out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
    {
      out[6 * a + b] = S(ic[3 * a + b] + m * ((a == b ? cc : 0.0) - c[a] * c[b]));
      out[6 * a + b + 3] = S(m * cx[3 * a + b]);
      out[6 * (a + 3) + b] = S(m * cx[3 * b + a]);
      out[6 * (a + 3) + b + 3] = S(a == b ? m : 0.0);
    }
  return out;
}

/// The links' velocities in their own coordinates at (q, qd), with x = linkTransforms(q).
template <class S>
std::vector<SpatialVector<S>> linkVelocities(const KinematicTree& tree, const std::vector<LinkTransform<S>>& x,
                                             const S* qd)
{
  using namespace tree_detail;
  std::vector<SpatialVector<S>> v(tree.links.size());
  for (std::size_t i = 0; i < tree.links.size(); ++i)
  {
    const TreeLink& link = tree.links[i];
    const SpatialVector<S> joint = jointMotion(link, qd[i]);
    v[i] = link.parent < 0 ? joint : plus(motionToChild(x[i], v[link.parent]), joint);
  }
  return v;
}

/// tau = M(q) qdd + h(q, qd) by the recursive Newton-Euler algorithm, with gravity in h where `with_gravity`; qd or
/// qdd null: zero.
template <class S>
void inverseDynamics(const KinematicTree& tree, const std::vector<LinkTransform<S>>& x, const S* qd, const S* qdd,
                     bool with_gravity, S* tau)
{
  using namespace tree_detail;
  const std::size_t n = tree.links.size();
  const Vector3<S> zero{S(0.0), S(0.0), S(0.0)};
  // The world's acceleration -g: every link then carries its weight as an inertial force.
  const SpatialVector<S> base{
      zero, with_gravity ? Vector3<S>{S(-tree.gravity[0]), S(-tree.gravity[1]), S(-tree.gravity[2])} : zero};
  std::vector<SpatialVector<S>> v(n), f(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const TreeLink& link = tree.links[i];
    const bool root = link.parent < 0;
    const SpatialVector<S> joint_velocity = jointMotion(link, qd ? qd[i] : S(0.0));
    const SpatialVector<S> vp = root ? SpatialVector<S>{zero, zero} : motionToChild(x[i], v[link.parent]);
    v[i] = plus(vp, joint_velocity);
    // a_i = X a_parent + S qdd + v_i x S qd: kept in f until the inertia multiplies it.
    const SpatialVector<S> ap = motionToChild(x[i], root ? base : f[link.parent]);
    f[i] = plus(plus(ap, jointMotion(link, qdd ? qdd[i] : S(0.0))), crossMotion(v[i], joint_velocity));
  }
  // f holds the accelerations now; each link's force is I a + v x* I v, summed inward.
  std::vector<SpatialVector<S>> force(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const SpatialInertia<S> inertia = linkInertia<S>(tree.links[i]);
    force[i] = plus(times(inertia, f[i]), crossForce(v[i], times(inertia, v[i])));
  }
  for (std::size_t i = n; i-- > 0;)
  {
    const TreeLink& link = tree.links[i];
    tau[i] = jointComponent(link, force[i]);
    if (link.parent >= 0)
      force[link.parent] = plus(force[link.parent], forceToParent(x[i], force[i]));
  }
}

/// M(q) by the composite-rigid-body algorithm (row-major n x n, symmetric to the bit: each entry computed once).
template <class S>
std::vector<S> massMatrix(const KinematicTree& tree, const std::vector<LinkTransform<S>>& x)
{
  using namespace tree_detail;
  const std::size_t n = tree.links.size();
  std::vector<SpatialInertia<S>> composite(n);
  for (std::size_t i = 0; i < n; ++i)
    composite[i] = linkInertia<S>(tree.links[i]);
  for (std::size_t i = n; i-- > 0;)
    if (tree.links[i].parent >= 0)
      addTo(composite[tree.links[i].parent], inertiaToParent(x[i], composite[i]));
  std::vector<S> m(n * n, S(0.0));
  for (std::size_t i = 0; i < n; ++i)
  {
    SpatialVector<S> f = times(composite[i], jointMotion(tree.links[i], S(1.0)));
    m[i * n + i] = jointComponent(tree.links[i], f);
    for (std::size_t j = i; tree.links[j].parent >= 0;)
    {
      f = forceToParent(x[j], f);
      j = static_cast<std::size_t>(tree.links[j].parent);
      m[i * n + j] = m[j * n + i] = jointComponent(tree.links[j], f);
    }
  }
  return m;
}

/// q'' = M^-1 (tau - h) by the articulated-body algorithm, O(n), without M.
template <class S>
std::vector<S> forwardDynamics(const KinematicTree& tree, const std::vector<LinkTransform<S>>& x, const S* qd,
                               const S* tau)
{
  using namespace tree_detail;
  const std::size_t n = tree.links.size();
  const Vector3<S> zero{S(0.0), S(0.0), S(0.0)};
  const std::vector<SpatialVector<S>> v = linkVelocities(tree, x, qd);
  std::vector<SpatialInertia<S>> articulated(n);
  std::vector<SpatialVector<S>> bias(n), velocity_product(n), u_vector(n);
  std::vector<S> d(n), u(n), inverse(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    articulated[i] = linkInertia<S>(tree.links[i]);
    velocity_product[i] = crossMotion(v[i], jointMotion(tree.links[i], qd[i]));
    bias[i] = crossForce(v[i], times(articulated[i], v[i]));
  }
  for (std::size_t i = n; i-- > 0;)
  {
    const TreeLink& link = tree.links[i];
    u_vector[i] = times(articulated[i], jointMotion(link, S(1.0)));  // U = I^A S
    d[i] = jointComponent(link, u_vector[i]);                        // D = S^T U
    u[i] = tau[i] - jointComponent(link, bias[i]);                   // u = tau - S^T p^A
    inverse[i] = S(1.0) / d[i];
    if (link.parent < 0)
      continue;
    // I^a = I^A - U U^T / D and p^a = p^A + I^a c + U u / D, carried to the parent (one division per link).
    SpatialInertia<S> reduced = articulated[i];
    const S uv[6] = {u_vector[i].angular[0], u_vector[i].angular[1], u_vector[i].angular[2],
                     u_vector[i].linear[0],  u_vector[i].linear[1],  u_vector[i].linear[2]};
    S scaled[6];
    for (int r = 0; r < 6; ++r)
      scaled[r] = uv[r] * inverse[i];
    // I^a S = 0: where S is a coordinate axis (a turn about, or a slide along, x, y or z of the link), its row and
    // column of I^a are zero, exactly, not I^A's entries less their rounded selves.
    const int along = coordinateAxis(link);
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c)
      {
        reduced[6 * r + c] = r == along || c == along ? S(0.0) : reduced[6 * r + c] - uv[r] * scaled[c];
        reduced[6 * c + r] = reduced[6 * r + c];
      }
    const S ratio = u[i] * inverse[i];
    const SpatialVector<S> carried =
        plus(plus(bias[i], times(reduced, velocity_product[i])),
             SpatialVector<S>{times(ratio, u_vector[i].angular), times(ratio, u_vector[i].linear)});
    addTo(articulated[link.parent], inertiaToParent(x[i], reduced));
    bias[link.parent] = plus(bias[link.parent], forceToParent(x[i], carried));
  }
  const SpatialVector<S> base{zero, Vector3<S>{S(-tree.gravity[0]), S(-tree.gravity[1]), S(-tree.gravity[2])}};
  std::vector<SpatialVector<S>> a(n);
  std::vector<S> qdd(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const TreeLink& link = tree.links[i];
    const SpatialVector<S> ap = plus(motionToChild(x[i], link.parent < 0 ? base : a[link.parent]), velocity_product[i]);
    qdd[i] = (u[i] - dot(u_vector[i], ap)) * inverse[i];
    a[i] = plus(ap, jointMotion(link, qdd[i]));
  }
  return qdd;
}

/// T = sum over links of 1/2 v_i . I_i v_i.
template <class S>
S kineticEnergy(const KinematicTree& tree, const std::vector<LinkTransform<S>>& x, const S* qd)
{
  using namespace tree_detail;
  const std::vector<SpatialVector<S>> v = linkVelocities(tree, x, qd);
  S energy(0.0);
  for (std::size_t i = 0; i < tree.links.size(); ++i)
    energy = energy + S(0.5) * dot(v[i], times(linkInertia<S>(tree.links[i]), v[i]));
  return energy;
}

}  // namespace lagrangian_sim
