// The 2D contact terms' loop, compiled for every SIMD target through Highway's dispatch (as the dipole
// block, core/simd.hpp): the loop is the plain `omp simd` loop over the stateless kernel
// contact_terms_2d, which GCC vectorises for each target's instruction set, so a portable build runs it
// with the CPU's widest vectors. Compiled with -fno-math-errno (CMakeLists.txt): sqrt's errno side
// effect would keep this loop scalar. Only this loop is in the file: in force_field_contacts.cpp the
// flag also let GCC vectorise parts of the wall loop, which changed their rounding.
#include "particles/contact_pair_2d.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "particles/contact_pair_2d.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::dem::HWY_NAMESPACE {
template <class N, class D, class T>
void Many(const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry, std::size_t count,
          const ContactTerms2D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
    contact_terms_2d<N, D, T>(a, row[q], entry[q], out.fx[q], out.fy[q], out.ti[q], out.tj[q], out.fn[q], out.delta[q]);
}

void TermsMany(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry,
               std::size_t count, const ContactTerms2D& out) {
  visit_laws(laws, [&]<class N, class D, class T>() { Many<N, D, T>(a, row, entry, count, out); });
}
}  // namespace magpile::dem::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::dem {
HWY_EXPORT(TermsMany);

void contact_terms_2d_many(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms2D& out) {
  HWY_DYNAMIC_DISPATCH(TermsMany)(laws, a, row, entry, count, out);
}
}  // namespace magpile::dem
#endif
