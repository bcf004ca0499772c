// Compiled with -fno-math-errno (CMakeLists.txt): sqrt's errno side effect would keep this loop
// scalar. Only this loop is in the file: in force_field_contacts.cpp the flag also let GCC vectorise parts
// of the wall loop, which changed their rounding.
#include "particles/contact_pair_2d.hpp"

namespace magpile::dem {

namespace {
template <class N, class D, class T>
void many(const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry, std::size_t count,
          const ContactTerms2D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
    contact_terms_2d<N, D, T>(a, row[q], entry[q], out.fx[q], out.fy[q], out.ti[q], out.tj[q], out.fn[q], out.delta[q]);
}
}  // namespace

void contact_terms_2d_many(const ContactLaws& laws, const ContactArrays2D& a, const std::uint32_t* row,
                           const std::uint32_t* entry, std::size_t count, const ContactTerms2D& out) {
  visit_laws(laws, [&]<class N, class D, class T>() { many<N, D, T>(a, row, entry, count, out); });
}

}  // namespace magpile::dem
