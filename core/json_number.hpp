// A double as magpile's JSON outputs hold it (--json, ledger records, tables): null where it is not a finite
// number, since JSON has no NaN or infinity and a missing measurement must read as "no data", not as 0.
#pragma once
#include <cmath>

#include <nlohmann/json.hpp>

namespace magpile {

inline nlohmann::json json_number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace magpile
