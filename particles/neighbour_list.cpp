#include "particles/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace magpile::dem {

namespace {

// The 3D build: cubic cells at least `reach` wide, each searching itself (partners of higher
// index) and the 13 neighbours that come after it in (z, y, x) order, so every pair of cells is
// visited once. The pairs are then sorted into rows (lower index first) for the CSR layout.
void build_3d(HalfList& l, const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
              const double* radius, double cut, double skin_len, double reach) {
  const std::size_t n = x.size();
  double lo[3] = {x[0], y[0], z[0]}, hi[3] = {x[0], y[0], z[0]};
  for (std::size_t i = 1; i < n; ++i) {
    const double p[3] = {x[i], y[i], z[i]};
    for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], p[a]); hi[a] = std::max(hi[a], p[a]); }
  }
  double cell = reach;
  long nc[3];
  while (true) {
    for (int a = 0; a < 3; ++a) nc[a] = long((hi[a] - lo[a]) / cell) + 1;
    if (double(nc[0]) * double(nc[1]) * double(nc[2]) <= 4.0 * double(n) + 64) break;
    cell *= 1.5;
  }
  const std::size_t ncell = std::size_t(nc[0] * nc[1] * nc[2]);
  std::vector<std::uint32_t> cell_of(n), head(ncell + 1, 0), order(n);
  auto coord = [&](double v, int a) { return std::min(nc[a] - 1, long((v - lo[a]) / cell)); };
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = std::uint32_t((coord(z[i], 2) * nc[1] + coord(y[i], 1)) * nc[0] + coord(x[i], 0));
    ++head[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < head.size(); ++c) head[c] += head[c - 1];
  {
    std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = std::uint32_t(i);
  }
  std::vector<std::uint32_t> pa, pb;  // pairs, pa < pb
  auto test = [&](std::uint32_t a, std::uint32_t b) {
    const double dx = x[b] - x[a], dy = y[b] - y[a], dz = z[b] - z[a];
    const double lim = cut + skin_len + (radius ? radius[a] + radius[b] : 0.0);
    if (dx * dx + dy * dy + dz * dz < lim * lim) {
      pa.push_back(std::min(a, b));
      pb.push_back(std::max(a, b));
    }
  };
  for (long cz = 0; cz < nc[2]; ++cz)
    for (long cy = 0; cy < nc[1]; ++cy)
      for (long cx = 0; cx < nc[0]; ++cx) {
        const std::size_t c = std::size_t((cz * nc[1] + cy) * nc[0] + cx);
        for (std::uint32_t q = head[c]; q < head[c + 1]; ++q)
          for (std::uint32_t r = q + 1; r < head[c + 1]; ++r) test(order[q], order[r]);
        // The 13 forward neighbours: (dz, dy, dx) lexicographically after (0, 0, 0).
        for (long oz = 0; oz <= 1; ++oz)
          for (long oy = (oz ? -1 : 0); oy <= 1; ++oy)
            for (long ox = (oz || oy ? -1 : 1); ox <= 1; ++ox) {
              const long ex = cx + ox, ey = cy + oy, ez = cz + oz;
              if (ex < 0 || ey < 0 || ex >= nc[0] || ey >= nc[1] || ez >= nc[2]) continue;
              const std::size_t e = std::size_t((ez * nc[1] + ey) * nc[0] + ex);
              for (std::uint32_t q = head[c]; q < head[c + 1]; ++q)
                for (std::uint32_t r = head[e]; r < head[e + 1]; ++r) test(order[q], order[r]);
            }
      }
  for (const auto a : pa) ++l.start[a + 1];
  for (std::size_t i = 0; i < n; ++i) l.start[i + 1] += l.start[i];
  l.j.resize(pa.size());
  std::vector<std::uint32_t> fill(l.start.begin(), l.start.end() - 1);
  for (std::size_t k = 0; k < pa.size(); ++k) l.j[fill[pa[k]]++] = pb[k];
  for (std::size_t i = 0; i < n; ++i)
    std::sort(l.j.begin() + std::ptrdiff_t(l.start[i]), l.j.begin() + std::ptrdiff_t(l.start[i + 1]));
}

}  // namespace

void HalfList::anchor(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>* z,
                      double cut, double skin_len) {
  cutoff = cut;
  skin = skin_len;
  ++builds;
  x0 = x;
  y0 = y;
  if (z) z0 = *z;
  else z0.clear();
  start.assign(x.size() + 1, 0);
  j.clear();
}

void HalfList::build(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>* z,
                     const double* radius, double cut, double skin_len) {
  const std::size_t n = x.size();
  anchor(x, y, z, cut, skin_len);
  if (n == 0) return;
  double rmax = 0;
  if (radius)
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, radius[i]);
  const double reach = cut + skin_len + 2 * rmax;  // largest pair distance the list must hold
  if (z) {
    build_3d(*this, x, y, *z, radius, cut, skin_len, reach);
    return;
  }
  double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]); xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]); ymax = std::max(ymax, y[i]);
  }
  // Cells at least `reach` wide; cap their number so a stray grain far away cannot blow up memory.
  double cell = reach;
  auto count = [&](double c) {
    return std::pair<long, long>{long((xmax - xmin) / c) + 1, long((ymax - ymin) / c) + 1};
  };
  while (true) {
    auto [nx, ny] = count(cell);
    if (double(nx) * double(ny) <= 4.0 * double(n) + 64) break;
    cell *= 1.5;
  }
  const auto [nx, ny] = count(cell);
  std::vector<std::uint32_t> cell_of(n), head(std::size_t(nx * ny) + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(nx - 1, long((x[i] - xmin) / cell));
    const long cy = std::min(ny - 1, long((y[i] - ymin) / cell));
    cell_of[i] = std::uint32_t(cy * nx + cx);
    ++head[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < head.size(); ++c) head[c] += head[c - 1];
  {
    std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = std::uint32_t(i);  // increasing i per cell
  }
  std::vector<std::uint32_t> buf;
  for (std::size_t i = 0; i < n; ++i) {
    buf.clear();
    const long cx = long(cell_of[i] % std::uint32_t(nx)), cy = long(cell_of[i] / std::uint32_t(nx));
    for (long oy = std::max(0L, cy - 1); oy <= std::min(ny - 1, cy + 1); ++oy)
      for (long ox = std::max(0L, cx - 1); ox <= std::min(nx - 1, cx + 1); ++ox) {
        const std::size_t c = std::size_t(oy * nx + ox);
        for (std::uint32_t q = head[c]; q < head[c + 1]; ++q) {
          const std::uint32_t k = order[q];
          if (k <= i) continue;
          const double dx = x[k] - x[i], dy = y[k] - y[i];
          const double lim = cut + skin_len + (radius ? radius[i] + radius[k] : 0.0);
          if (dx * dx + dy * dy < lim * lim) buf.push_back(k);
        }
      }
    std::sort(buf.begin(), buf.end());
    j.insert(j.end(), buf.begin(), buf.end());
    start[i + 1] = std::uint32_t(j.size());
  }
}

bool HalfList::needs_rebuild(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>* z) const {
  if (x.size() != x0.size() || (z != nullptr) != !z0.empty()) return true;
  const double lim2 = 0.25 * skin * skin;
  // The largest displacement in stretches of 256 grains (a vectorised max; an exit per grain kept
  // the loop scalar), leaving at the first stretch past the limit.
  const std::size_t n = x.size();
  const double *px = x.data(), *py = y.data(), *qx = x0.data(), *qy = y0.data();
  const double *pz = z ? z->data() : nullptr, *qz = z0.data();
  for (std::size_t a = 0; a < n; a += 256) {
    const std::size_t b = std::min(n, a + 256);
    double worst = 0;
    if (pz) {
#pragma omp simd reduction(max : worst)
      for (std::size_t i = a; i < b; ++i) {
        const double dx = px[i] - qx[i], dy = py[i] - qy[i], dz = pz[i] - qz[i];
        worst = std::max(worst, dx * dx + dy * dy + dz * dz);
      }
    } else {
#pragma omp simd reduction(max : worst)
      for (std::size_t i = a; i < b; ++i) {
        const double dx = px[i] - qx[i], dy = py[i] - qy[i];
        worst = std::max(worst, dx * dx + dy * dy);
      }
    }
    if (worst > lim2) return true;
  }
  return false;
}

}  // namespace magpile::dem
