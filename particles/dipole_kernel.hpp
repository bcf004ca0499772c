// Force between two induced point dipoles aligned with a uniform field (thesis §2.5.3, §3.3.4).
//
// Both moments lie along the unit field direction b, with magnitudes m_i, m_j (signed: a
// diamagnetic grain has m < 0; only the product matters). With r = x_j - x_i, c = b . r/|r|:
//
//   E    = mu0 m_i m_j (1 - 3 c^2) / (4 pi r^3)                                  (eq. 3.38)
//   F_j  = -grad_{x_j} E = K / r^5 [ (1 - 5 (b.r)^2 / r^2) r + 2 (b.r) b ],  K = 3 mu0 m_i m_j / (4 pi)
//   F_i  = -F_j                                                                 (Newton's third law)
//
// Projected onto b and onto the perpendicular plane this is eqs. 3.42-3.43; its radial part is
// F.r^ = K (1 - 3 c^2) / r^4 (eq. 3.40, 4.3). Aligned induced moments feel no torque (m x B = 0),
// so the force is all there is. For two touching equal grains: c = 1 gives -2K/d^4 = -F_v
// (attraction), c = 0 gives +K/d^4 = F_v/2 (repulsion).
//
// The kernels are stateless and branch-free so that the force loop can vectorise them and a
// unit test can call them directly.
#pragma once
#include <cmath>
#include <numbers>

#include "core/magnetism.hpp"

namespace magpile::dipole {

// K = 3 mu0 m_i m_j / (4 pi), the prefactor of every expression below.
inline constexpr double prefactor(double m_i, double m_j) {
  return 3.0 * magnetism::kMu0 * m_i * m_j / (4.0 * std::numbers::pi);
}

struct Force { double x, y, z; };

// The force's arithmetic, written once for any number type T: double here, a SIMD vector of doubles in
// the dipole sum's block kernel (particles/dipole_block.cpp), with `op` its multiply (mul), add,
// multiply-add (mul_add(a, b, c) = a b + c) and negated multiply-add (neg_mul_add(a, b, c) = c - a b).
// With s = sqrt(5) b.r the bracket is (1 - s^2 / r^2) r + s (2 / sqrt(5)) b, so the callers pass the
// field direction twice, folded: b5 = sqrt(5) b and b2 = (2 / sqrt(5)) b (two multiplies fewer per pair).
// D3 = false: the in-plane force (dz and b_z drop out, b.r = b_x dx + b_y dy). Always inlined: the block
// kernel's per-target code calls it with vector types, and a call out of line would be compiled for the
// baseline instruction set, not the caller's.
inline constexpr double kSqrt5 = 2.23606797749978969641;
template <bool D3, class Ops, class T>
[[gnu::always_inline]] inline void folded_force(const Ops& op, T dx, T dy, T dz, T inv_r, T inv_r2, const T b5[3], const T b2[3], T K, T one,
                         T f[3]) {
  const T inv_r5 = op.mul(op.mul(inv_r2, inv_r2), inv_r);
  T s = op.mul_add(b5[1], dy, op.mul(b5[0], dx));
  if constexpr (D3) s = op.mul_add(b5[2], dz, s);
  const T Kr5 = op.mul(K, inv_r5);
  const T a = op.mul(Kr5, op.neg_mul_add(op.mul(s, s), inv_r2, one));
  const T bc = op.mul(Kr5, s);
  f[0] = op.mul_add(a, dx, op.mul(bc, b2[0]));
  f[1] = op.mul_add(a, dy, op.mul(bc, b2[1]));
  if constexpr (D3) f[2] = op.mul_add(a, dz, op.mul(bc, b2[2]));
}
struct ScalarOps {
  static double mul(double a, double b) { return a * b; }
  static double mul_add(double a, double b, double c) { return a * b + c; }
  static double neg_mul_add(double a, double b, double c) { return c - a * b; }
};

// The force from 1/r and 1/r^2 (each caller forms them in its own order, below).
inline Force pair_force_from(double dx, double dy, double dz, double inv_r, double inv_r2, double bx, double by,
                             double bz, double K) {
  const double b5[3] = {kSqrt5 * bx, kSqrt5 * by, kSqrt5 * bz};
  const double b2[3] = {2.0 / kSqrt5 * bx, 2.0 / kSqrt5 * by, 2.0 / kSqrt5 * bz};
  double f[3];
  folded_force<true>(ScalarOps{}, dx, dy, dz, inv_r, inv_r2, b5, b2, K, 1.0, f);
  return {f[0], f[1], f[2]};
}

// Force on j from i, with separation (dx, dy, dz) = x_j - x_i and unit field direction (bx, by, bz).
inline Force pair_force(double dx, double dy, double dz, double bx, double by, double bz, double K) {
  const double inv_r2 = 1.0 / (dx * dx + dy * dy + dz * dz);
  return pair_force_from(dx, dy, dz, std::sqrt(inv_r2), inv_r2, bx, by, bz, K);
}

// The in-plane components of pair_force for an in-plane separation (dz = 0), any b: the same
// operations in the same order, so the two agree to rounding (tested). b_z drops out because
// b.r = b_x dx + b_y dy. This is the form the 2D force loop vectorises (dipole_sum.cpp).
struct Force2 { double x, y; };
inline Force2 pair_force_2d_from(double dx, double dy, double inv_r, double inv_r2, double bx, double by, double K) {
  const double b5[3] = {kSqrt5 * bx, kSqrt5 * by, 0.0};
  const double b2[3] = {2.0 / kSqrt5 * bx, 2.0 / kSqrt5 * by, 0.0};
  double f[3];
  folded_force<false>(ScalarOps{}, dx, dy, 0.0, inv_r, inv_r2, b5, b2, K, 1.0, f);
  return {f[0], f[1]};
}
inline Force2 pair_force_2d(double dx, double dy, double bx, double by, double K) {
  const double inv_r2 = 1.0 / (dx * dx + dy * dy);
  return pair_force_2d_from(dx, dy, std::sqrt(inv_r2), inv_r2, bx, by, K);
}

// The same two forces from 1/r instead of r^2. The split parts of multiple time stepping need
// r = sqrt(r^2) for their switch weight anyway, so 1/r costs one divide and the square root of
// 1/r^2 is saved: two divider operations per pair instead of three, where the divider bounds the
// kernel (docs/benchmarks.md, "AVX-512 block kernel"). Agrees with pair_force to rounding (tested).
inline Force pair_force_inv_r(double dx, double dy, double dz, double inv_r, double bx, double by, double bz, double K) {
  return pair_force_from(dx, dy, dz, inv_r, inv_r * inv_r, bx, by, bz, K);
}
inline Force2 pair_force_2d_inv_r(double dx, double dy, double inv_r, double bx, double by, double K) {
  return pair_force_2d_from(dx, dy, inv_r, inv_r * inv_r, bx, by, K);
}

// Weight of the near part of a pair in the r-RESPA split of the dipole force: 1 up to
// r_in, 0 from r_in + width on, the C1 Hermite step 1 - x^2 (3 - 2 x) between. The near force is
// S(r) F and the far force (1 - S(r)) F: they add up to F exactly, and a pair crossing the split
// sees its slow part switched on smoothly, which is what keeps impulse MTS free of the energy
// kicks a sharp split gives (Tuckerman, Berne & Martyna, J. Chem. Phys. 97, 1990 (1992); Humphreys,
// Friesner & Berne, J. Phys. Chem. 98, 6885 (1994)). Branch-free so loops vectorise.
inline double near_weight(double r, double r_in, double inv_width) {
  // Selects, not std::fmin/fmax: those keep NaN semantics and are library calls that stop the pair loop vectorising.
  double x = (r - r_in) * inv_width;
  x = x < 0.0 ? 0.0 : x;
  x = x > 1.0 ? 1.0 : x;
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

// Interaction energy E (eq. 3.38).
inline double pair_energy(double dx, double dy, double dz, double bx, double by, double bz, double K) {
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double r = std::sqrt(r2);
  const double br = bx * dx + by * dy + bz * dz;
  // mu0 m_i m_j / (4 pi) = K / 3
  return (K / 3.0) * (1.0 - 3.0 * br * br / r2) / (r2 * r);
}

// Radial component F.r^ (eq. 4.3): negative for attraction. Used for F_total and F_net (§4.2.6).
inline double radial_force(double dx, double dy, double dz, double bx, double by, double bz, double K) {
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double br = bx * dx + by * dy + bz * dz;
  return K * (1.0 - 3.0 * br * br / r2) / (r2 * r2);
}

}  // namespace magpile::dipole
