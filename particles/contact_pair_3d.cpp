// The 3D contact terms' loop, compiled for every SIMD target through Highway's dispatch (as the 2D one,
// contact_pair_2d.cpp): a plain `omp simd` loop over the stateless kernel contact_terms_3d, which GCC
// vectorises for each target's instruction set. Compiled with -fno-math-errno (CMakeLists.txt): sqrt's
// errno side effect would keep the loop scalar.
#include "particles/contact_pair_3d.hpp"

#include "particles/contact_models.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "particles/contact_pair_3d.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::dem::HWY_NAMESPACE {
template <class N, class D, class T>
void Many(const ContactArrays3D& a, const std::uint32_t* row, const std::uint32_t* entry, std::size_t count,
          const ContactTerms3D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    PairTerms o;
    contact_terms_3d<N, D, T>(a, row[q], entry[q], o);
    out.fx[q] = o.fx; out.fy[q] = o.fy; out.ti[q] = o.ti; out.tj[q] = o.tj; out.fn[q] = o.fn; out.delta[q] = o.delta;
    out.fz[q] = o.fz; out.tix[q] = o.tix; out.tiy[q] = o.tiy; out.tjx[q] = o.tjx; out.tjy[q] = o.tjy;
  }
}

void TermsMany(const ContactLaws& laws, const ContactArrays3D& a, const std::uint32_t* row, const std::uint32_t* entry,
               std::size_t count, const ContactTerms3D& out) {
  visit_laws(laws, [&]<class N, class D, class T>() { Many<N, D, T>(a, row, entry, count, out); });
}
}  // namespace magpile::dem::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::dem {
HWY_EXPORT(TermsMany);

void contact_terms_3d_many(const ContactLaws& laws, const ContactArrays3D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms3D& out) {
  HWY_DYNAMIC_DISPATCH(TermsMany)(laws, a, row, entry, count, out);
}
}  // namespace magpile::dem
#endif
