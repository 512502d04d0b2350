#include "gaitlab/common/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace gaitlab {

char* write_number(char* out, double value) {
  char* end = std::to_chars(out, out + kMaxNumberChars - 2, value).ptr;
  // The shortest form lacks both '.' and 'e' only for a whole number in fixed notation, so
  // only whole numbers need the search.
  if (std::isfinite(value) && value == std::trunc(value) &&
      std::find_if(out, end, [](char c) { return c == '.' || c == 'e'; }) == end) {
    *end++ = '.';
    *end++ = '0';
  }
  return end;
}

void append_number(std::string& out, double value) {
  char buffer[kMaxNumberChars];
  out.append(buffer, write_number(buffer, value));
}

std::string format_number(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

}  // namespace gaitlab
