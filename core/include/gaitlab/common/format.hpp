// Small text helpers shared by error messages and outputs.
#pragma once

#include <cstddef>
#include <string>

namespace gaitlab {

// Shortest text that reads back as the same double, with ".0" on whole numbers: "1.0", "1.4".
std::string format_number(double value);
// The same text appended to `out`, with no allocation of its own.
void append_number(std::string& out, double value);
// The most characters write_number() writes ("-2.2250738585072014e-308" and room to spare).
inline constexpr std::size_t kMaxNumberChars = 32;
// The same text written at `out`, which has room for kMaxNumberChars; returns its end. The
// CSV writer's path: a whole row formatted into one buffer, no string grown per number.
char* write_number(char* out, double value);

}  // namespace gaitlab
