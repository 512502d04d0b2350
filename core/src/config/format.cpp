#include "gaitlab/config/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace gaitlab {

void append_number(std::string& out, double value) {
  char buffer[64];
  char* end = std::to_chars(buffer, buffer + sizeof buffer - 2, value).ptr;
  if (std::isfinite(value) &&
      std::find_if(buffer, end, [](char c) { return c == '.' || c == 'e'; }) == end) {
    *end++ = '.';
    *end++ = '0';
  }
  out.append(buffer, end);
}

std::string format_number(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

}  // namespace gaitlab
