// Compiled with -fno-math-errno (CMakeLists.txt): sqrt's errno side effect would keep this loop
// scalar. Only this loop is in the file: in dem_contacts.cpp the flag also let GCC vectorise parts
// of the wall loop, which changed their rounding.
#include "particles/contact_pair_2d.hpp"

namespace magpile::dem {

template <NormalLaw N, DampingLaw D, TangentialLaw T>
void contact_terms_2d_many(const ContactArrays2D& a, const std::uint32_t* row, const std::uint32_t* entry,
                           std::size_t count, const ContactTerms2D& out) {
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
    contact_terms_2d<N, D, T>(a, row[q], entry[q], out.fx[q], out.fy[q], out.ti[q], out.tj[q], out.fn[q], out.delta[q]);
}

#define MAGPILE_INSTANTIATE(Nn, Dd, Tt)                                                                            \
  template void contact_terms_2d_many<NormalLaw::Nn, DampingLaw::Dd, TangentialLaw::Tt>(                            \
      const ContactArrays2D&, const std::uint32_t*, const std::uint32_t*, std::size_t, const ContactTerms2D&);
MAGPILE_INSTANTIATE(Linear, Linear, Viscous)
MAGPILE_INSTANTIATE(Linear, Linear, Static)
MAGPILE_INSTANTIATE(Linear, Nonlinear, Viscous)
MAGPILE_INSTANTIATE(Linear, Nonlinear, Static)
MAGPILE_INSTANTIATE(Hertz, Linear, Viscous)
MAGPILE_INSTANTIATE(Hertz, Linear, Static)
MAGPILE_INSTANTIATE(Hertz, Nonlinear, Viscous)
MAGPILE_INSTANTIATE(Hertz, Nonlinear, Static)
#undef MAGPILE_INSTANTIATE

}  // namespace magpile::dem
