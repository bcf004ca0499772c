// The contact terms' loops (contact_terms_2d_many, contact_terms_3d_many), compiled for every SIMD target
// through Highway's dispatch (as the dipole block, core/simd.hpp): each is a plain `omp simd` loop over
// the stateless kernel (contact_pair_2d.hpp, contact_pair_3d.hpp), which GCC vectorises for each
// target's instruction set, so a portable build runs them with the CPU's widest vectors. Compiled with
// -fno-math-errno (CMakeLists.txt): sqrt's errno side effect would keep the loops scalar. Only these
// loops are in the file: in force_field_contacts.cpp the flag also let GCC vectorise parts of the wall
// loop, which changed their rounding.
#include <type_traits>

#include "particles/contact_pair_2d.hpp"
#include "particles/contact_pair_3d.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "particles/contact_terms_many.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::dem::HWY_NAMESPACE {
// flatten: the kernel and the laws it calls must be inlined into the loop, or the loop calls their one
// out-of-line copy (compiled for the baseline ISA, outside Highway's per-target region) once per contact
// and nothing is vectorised.
template <class N, class D, class T>
[[gnu::flatten]] void Many2D(const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry, std::size_t count,
            const ContactTerms2D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
    contact_terms_2d<N, D, T>(a, row[q], entry[q], out.fx[q], out.fy[q], out.ti[q], out.tj[q], out.fn[q], out.delta[q]);
}

template <class N, class D, class T, class Rl>
[[gnu::flatten]] void Many3D(const ContactArrays3D& a, const std::uint32_t* row, const std::uint32_t* entry, std::size_t count,
            const ContactTerms3D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    PairTerms o;
    contact_terms_3d<N, D, T, Rl>(a, row[q], entry[q], o);
    out.fx[q] = o.fx; out.fy[q] = o.fy; out.ti[q] = o.ti; out.tj[q] = o.tj; out.fn[q] = o.fn; out.delta[q] = o.delta;
    out.fz[q] = o.fz; out.tix[q] = o.tix; out.tiy[q] = o.tiy; out.tjx[q] = o.tjx; out.tjy[q] = o.tjy;
  }
}

// One entry per dimension; the arrays' type says which.
template <class Arrays, class Out>
void TermsMany(const ContactLaws& laws, const Arrays& a, const std::uint32_t* row, const std::uint32_t* entry,
               std::size_t count, const Out& out) {
  visit_laws(laws, [&]<class N, class D, class T>() {
    if constexpr (std::is_same_v<Arrays, ContactArrays3D>) {
      if (a.p.mu_roll > 0) Many3D<N, D, T, RollingResistance>(a, row, entry, count, out);
      else Many3D<N, D, T, NoRolling>(a, row, entry, count, out);
    } else {
      Many2D<N, D, T>(a, row, entry, count, out);
    }
  });
}
void TermsMany2D(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry,
                 std::size_t count, const ContactTerms2D& out) {
  TermsMany(laws, a, row, entry, count, out);
}
void TermsMany3D(const ContactLaws& laws, const ContactArrays3D& a, const std::uint32_t* row, const std::uint32_t* entry,
                 std::size_t count, const ContactTerms3D& out) {
  TermsMany(laws, a, row, entry, count, out);
}
}  // namespace magpile::dem::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::dem {
HWY_EXPORT(TermsMany2D);
HWY_EXPORT(TermsMany3D);

void contact_terms_2d_many(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms2D& out) {
  HWY_DYNAMIC_DISPATCH(TermsMany2D)(laws, a, row, entry, count, out);
}
void contact_terms_3d_many(const ContactLaws& laws, const ContactArrays3D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms3D& out) {
  HWY_DYNAMIC_DISPATCH(TermsMany3D)(laws, a, row, entry, count, out);
}
}  // namespace magpile::dem
#endif
