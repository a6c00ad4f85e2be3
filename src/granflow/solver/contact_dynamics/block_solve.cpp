#include "granflow/solver/contact_dynamics/block_solve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace granflow {

namespace {

constexpr int kMaxRestartSet = 6;         // restarts from every subset opened up to this many contacts
constexpr int kMaxTotalIterations = 240;  // Newton iterations of all starts of one solve
constexpr int kMaxRows = 3 * kMaxBlockContacts;
constexpr int kMaxDofs = 6 * kMaxBlockGrains;
// fixed capacity: no allocation in the solve
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
using Wrench = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxRows>;
using Dofs = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;

Eigen::Vector3d eig(const Vec3& a) { return {a.x, a.y, a.z}; }

// A unit vector normal to n (the first tangent of the local frame).
Vec3 tangent(const Vec3& n) {
  const Vec3 axis = std::abs(n.x) < 0.57 ? Vec3{1, 0, 0} : (std::abs(n.y) < 0.57 ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  const Vec3 t = cross(n, axis);
  return t * (1.0 / norm(t));
}

// The block's fixed data: frames, wrench map G, Delassus W, and the velocities at x⁰.
struct Block {
  int k = 0;
  Vec3 e[kMaxBlockContacts][3];  // per contact: n, t1, t2
  Wrench g;
  Mat w;
  Vec x0, u0;
};

// The block's grains' velocities, six per grain (v, ω).
Dofs velocities(std::span<const BlockGrain> grains) {
  Dofs u(6 * static_cast<int>(grains.size()));
  for (std::size_t q = 0; q < grains.size(); ++q) u.segment<6>(6 * static_cast<int>(q)) << eig(grains[q].v), eig(grains[q].w);
  return u;
}

Block make_block(std::span<const BlockGrain> grains, std::span<const BlockContact> cs) {
  Block b;
  b.k = static_cast<int>(cs.size());
  const int rows = 3 * b.k;
  const int dofs = 6 * static_cast<int>(grains.size());
  b.g.setZero(dofs, rows);
  b.x0.resize(rows);
  for (int c = 0; c < b.k; ++c) {
    const BlockContact& ct = cs[static_cast<std::size_t>(c)];
    b.e[c][0] = ct.n;
    b.e[c][1] = tangent(ct.n);
    b.e[c][2] = cross(ct.n, b.e[c][1]);
    for (int a = 0; a < 3; ++a) {
      const Vec3& ax = b.e[c][a];
      // +R on grain a at arm a along -n; -R on grain b at arm_b along +n (local_solve.hpp)
      b.g.block<6, 1>(6 * ct.a, 3 * c + a) << eig(ax), eig(-ct.arm * cross(ct.n, ax));
      if (ct.b >= 0) b.g.block<6, 1>(6 * ct.b, 3 * c + a) << eig(-ax), eig(-ct.arm_b * cross(ct.n, ax));
      b.x0(3 * c + a) = a == 0 ? ct.rn : dot(ct.rt, ax);
    }
  }
  b.u0 = b.g.transpose() * velocities(grains);  // u_c = G_cᵀ U - E_cᵀ P_c
  for (int c = 0; c < b.k; ++c) {
    const BlockContact& ct = cs[static_cast<std::size_t>(c)];
    if (ct.b >= 0) continue;
    for (int a = 0; a < 3; ++a) b.u0(3 * c + a) -= dot(ct.partner, b.e[c][a]);
  }
  Dofs minv(dofs);
  for (std::size_t q = 0; q < grains.size(); ++q) {
    const BlockGrain& gr = grains[q];
    minv.segment<6>(6 * static_cast<int>(q)) << gr.im, gr.im, gr.im, gr.ii, gr.ii, gr.ii;
  }
  b.w = b.g.transpose() * minv.asDiagonal() * b.g;
  return b;
}

// F(x) = x - P(x) (block_solve.hpp) and, with jac, its generalised Jacobian.
void residual(const Block& b, std::span<const BlockContact> cs, const Vec& x, Vec& f, Mat* jac) {
  const int rows = 3 * b.k;
  const Vec u = b.u0 + b.w * (x - b.x0);
  f.resize(rows);
  if (jac != nullptr) jac->setZero(rows, rows);
  for (int c = 0; c < b.k; ++c) {
    const BlockContact& ct = cs[static_cast<std::size_t>(c)];
    const int n = 3 * c;
    const double yn = x(n) - ct.inv_wnn * (u(n) + ct.bias);
    if (yn <= 0.0) {  // open
      f.segment<3>(n) = x.segment<3>(n);
      if (jac != nullptr) jac->block(n, n, 3, 3).setIdentity();
      continue;
    }
    f(n) = x(n) - yn;
    const Eigen::Vector2d z = x.segment<2>(n + 1) - ct.inv_wtt * u.segment<2>(n + 1);
    const double radius = ct.mu * yn;
    const double zn = z.norm();
    if (zn <= radius) {  // stick
      f.segment<2>(n + 1) = x.segment<2>(n + 1) - z;
      if (jac != nullptr) {
        jac->row(n) = ct.inv_wnn * b.w.row(n);
        jac->middleRows(n + 1, 2) = ct.inv_wtt * b.w.middleRows(n + 1, 2);
      }
      continue;
    }
    const Eigen::Vector2d zhat = z / zn;  // slide: zn > radius > 0
    f.segment<2>(n + 1) = x.segment<2>(n + 1) - radius * zhat;
    if (jac == nullptr) continue;
    jac->row(n) = ct.inv_wnn * b.w.row(n);
    Mat dyn = -ct.inv_wnn * b.w.row(n);  // dy_n = dx_n - ρ_n W_n dx
    dyn(0, n) += 1.0;
    Mat dz = -ct.inv_wtt * b.w.middleRows(n + 1, 2);  // dz = dx_t - ρ_t W_t dx
    dz(0, n + 1) += 1.0;
    dz(1, n + 2) += 1.0;
    const Eigen::Matrix2d proj = (Eigen::Matrix2d::Identity() - zhat * zhat.transpose()) * (radius / zn);
    Mat rows_t = -ct.mu * zhat * dyn - proj * dz;
    rows_t(0, n + 1) += 1.0;
    rows_t(1, n + 2) += 1.0;
    jac->middleRows(n + 1, 2) = rows_t;
  }
}

// P(x): the projected step of every contact at the velocities of x.
Vec project(const Block& b, std::span<const BlockContact> cs, const Vec& x) {
  Vec f;
  residual(b, cs, x, f, nullptr);
  return x - f;
}

// Newton from x with the line search (block_solve.hpp); x is the last iterate. Returns |F(x)|.
double newton(const Block& b, std::span<const BlockContact> cs, Vec& x, double solved, int max_iterations,
              int& iterations) {
  Vec f, trial_f;
  Mat jac;
  residual(b, cs, x, f, &jac);
  double phi = f.squaredNorm();
  for (int it = 0; it < max_iterations && std::sqrt(phi) > solved; ++it) {
    ++iterations;
    const Vec step = jac.completeOrthogonalDecomposition().solve(-f);
    double alpha = 1.0;
    bool moved = false;
    for (int halving = 0; halving < 12; ++halving, alpha *= 0.5) {
      const Vec trial = x + alpha * step;
      residual(b, cs, trial, trial_f, nullptr);
      const double trial_phi = trial_f.squaredNorm();
      if (trial_phi < (1.0 - 1e-4 * alpha) * phi) {
        x = trial;
        phi = trial_phi;
        moved = true;
        break;
      }
    }
    if (!moved) break;
    residual(b, cs, x, f, &jac);
  }
  return std::sqrt(phi);
}

// Applies the impulse changes R_new - R_old of every contact to the grains, as the local
// solve does (local_solve.hpp), and stores the new impulses.
void apply(std::span<BlockGrain> grains, std::span<BlockContact> contacts, const Block& b, const Vec& x) {
  for (int c = 0; c < b.k; ++c) {
    BlockContact& ct = contacts[static_cast<std::size_t>(c)];
    const Vec3 rt = x(3 * c + 1) * b.e[c][1] + x(3 * c + 2) * b.e[c][2];
    const Vec3 dr = (x(3 * c) * ct.n + rt) - (ct.rn * ct.n + ct.rt);
    const Vec3 n_x_dr = cross(ct.n, dr);
    BlockGrain& ga = grains[static_cast<std::size_t>(ct.a)];
    ga.v += ga.im * dr;
    ga.w -= (ct.arm * ga.ii) * n_x_dr;
    if (ct.b >= 0) {
      BlockGrain& gb = grains[static_cast<std::size_t>(ct.b)];
      gb.v -= gb.im * dr;
      gb.w -= (ct.arm_b * gb.ii) * n_x_dr;
    }
    ct.rn = x(3 * c);
    ct.rt = rt;
  }
}

}  // namespace

BlockResult solve_block(std::span<BlockGrain> grains, std::span<BlockContact> contacts, int max_iterations) {
  BlockResult res;
  if (contacts.size() < 2 || contacts.size() > static_cast<std::size_t>(kMaxBlockContacts)) return res;
  if (grains.empty() || grains.size() > static_cast<std::size_t>(kMaxBlockGrains)) return res;
  const std::span<const BlockContact> cs(contacts.data(), contacts.size());
  const Block b = make_block(grains, cs);
  Vec f;
  residual(b, cs, b.x0, f, nullptr);
  res.residual_before = f.norm();
  // |F| of a solution: the round-off of the impulses, the larger of x⁰ and one projected
  // step P(x⁰). One threshold for "solved" everywhere: a block already solved is left as it is.
  const double scale = std::max(b.x0.cwiseAbs().maxCoeff(), (b.x0 - f).cwiseAbs().maxCoeff());
  const double solved = 1e-11 * std::max(scale, std::numeric_limits<double>::min());
  if (res.residual_before <= solved) return res;
  // From the current impulses first. Where Newton stalls there (a least-squares point of
  // a wrong set of statuses), from each set of contacts opened (impulse 0), the others as
  // they are: every subset up to kMaxRestartSet contacts, else each contact alone. Of the
  // solutions found, the nearest to the current impulses: the block's solutions are not
  // unique (its self-stress is free), and the nearest keeps the most of it. The Newton
  // iterations of all starts together are at most kMaxTotalIterations.
  // Newton aims ten times below the threshold, so that P(x) of its last iterate is under it
  const double aim = 0.1 * solved;
  Vec x = b.x0;
  bool found = newton(b, cs, x, aim, max_iterations, res.iterations) <= solved;
  if (!found) {
    double nearest = std::numeric_limits<double>::infinity();
    const bool subsets = b.k <= kMaxRestartSet;
    const unsigned starts = subsets ? (1u << b.k) : static_cast<unsigned>(b.k) + 1u;
    for (unsigned start = 1; start < starts && res.iterations < kMaxTotalIterations; ++start) {
      const unsigned open = subsets ? start : 1u << (start - 1);
      Vec trial = b.x0;
      for (int c = 0; c < b.k; ++c)
        if (open & (1u << c)) trial.segment<3>(3 * c).setZero();
      if (newton(b, cs, trial, aim, max_iterations, res.iterations) > solved) continue;
      const double distance = (trial - b.x0).squaredNorm();
      if (distance < nearest) {
        nearest = distance;
        x = trial;
        found = true;
        res.start = static_cast<int>(open);
      }
    }
  }
  if (!found) return res;
  const Vec xp = project(b, cs, x);
  residual(b, cs, xp, f, nullptr);
  res.residual_after = f.norm();
  if (!(res.residual_after <= solved)) return res;
  res.taken = true;
  apply(grains, contacts, b, xp);
  return res;
}

}  // namespace granflow
