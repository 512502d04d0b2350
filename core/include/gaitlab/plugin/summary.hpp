// A plugin's section of summary.json: "key" or "a.b.c" paths to values.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>

namespace gaitlab {

using SummaryValue = std::variant<double, std::int64_t, bool, std::string>;
using SummarySection = std::map<std::string, SummaryValue>;

}  // namespace gaitlab
