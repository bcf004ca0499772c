// Cell lists and half Verlet lists with a skin (thesis §2.5.1: a cell grid so that only
// neighbouring cells are searched; a separate, coarser structure for the magnetic interaction).
// In 3D (§2.6) the grid is of cubic cells and each cell searches itself and 13 of its 26
// neighbours (the half stencil: every pair of cells is visited once).
//
// A HalfList holds each pair once (j > i by index) in CSR form: the neighbours of i are
// j[start[i] .. start[i+1]), in increasing index order, so force loops are deterministic and
// apply Newton's third law. The list covers pairs closer than cutoff + skin at build time; it
// stays valid until some grain has moved more than skin/2 (`needs_rebuild`).
#pragma once
#include <cstdint>
#include <vector>

namespace magpile::dem {

struct HalfList {
  std::vector<std::uint32_t> start;  // size n+1
  std::vector<std::uint32_t> j;
  std::vector<double> x0, y0, z0;    // positions at build time (z0 empty in 2D)
  double cutoff = 0, skin = 0;
  std::int64_t builds = 0;

  // pair_cut(i, j) adds to `cutoff` per pair (e.g. the contact list uses r_i + r_j); pass
  // per-grain radii to make the reach r_i + r_j + skin; for a fixed cutoff pass nullptr.
  // z = nullptr: 2D (grains in the x-y plane).
  void build(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>* z,
             const double* radius, double cut, double skin_len);
  void build(const std::vector<double>& x, const std::vector<double>& y, const double* radius, double cut,
             double skin_len) {
    build(x, y, nullptr, radius, cut, skin_len);
  }
  // Records the build-time positions and reach, and no pairs (pairs() = 0, start all 0): for a
  // sum that finds its partners itself but keeps the skin rule (DipoleSum's windows, which use
  // only x0, y0, z0, cutoff and skin). Listing the ~160 pairs per grain of a 12.5 d dipole
  // cutoff would cost most of a rebuild, for pairs nobody reads.
  void anchor(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>* z, double cut,
              double skin_len);
  bool needs_rebuild(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>* z = nullptr) const;
  std::size_t pairs() const { return j.size(); }
};

}  // namespace magpile::dem
