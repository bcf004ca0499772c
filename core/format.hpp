// Numbers in messages: `significant` digits, as a stream prints them (1e-05, 0.0125, 180).
#pragma once
#include <sstream>
#include <string>

namespace magpile {

inline std::string format_number(double v, int significant) {
  std::ostringstream os;
  os.precision(significant);
  os << v;
  return os.str();
}

}  // namespace magpile
