// Angle conversions, named by what they multiply: degrees = radians * kDegPerRad. Inside, every
// angle is in radians (SI); degrees appear only in parameters (continuum.alpha, ...) and outputs.
#pragma once
#include <numbers>

namespace magpile {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace magpile
