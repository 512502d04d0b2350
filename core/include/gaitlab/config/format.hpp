// Small text helpers shared by error messages and outputs.
#pragma once

#include <string>

namespace gaitlab {

// Shortest text that reads back as the same double, with ".0" on whole numbers: "1.0", "1.4".
std::string format_number(double value);
// The same text appended to `out`, with no allocation of its own (the CSV writer's path).
void append_number(std::string& out, double value);

}  // namespace gaitlab
