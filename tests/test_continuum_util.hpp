// Shared helper of the [continuum] tests: a schema with the core and continuum blocks.
#pragma once
#include "continuum/continuum_params.hpp"
#include "core/common_params.hpp"
#include "core/params.hpp"

namespace magpile::continuum::testing {

inline const ParamSchema& schema() {
  static const ParamSchema s = [] {
    ParamSchema x;
    declare_common_parameters(x);
    declare_continuum_parameters(x);
    return x;
  }();
  return s;
}

}  // namespace magpile::continuum::testing
