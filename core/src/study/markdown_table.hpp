// The pieces of the study's markdown tables (study.md, crosscheck.md).
#pragma once

#include <cstdio>
#include <string>

#include "gaitlab/common/format.hpp"

namespace gaitlab::table {

// `digits` significant digits ("%g": inf as "inf"): a table's figures, not the values
// themselves (study.csv and crosscheck.csv keep those).
inline std::string significant(double value, int digits) {
  char text[kMaxNumberChars];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

// Appends " text |", a markdown table cell (piece by piece: GCC 12 warns falsely on
// "literal" + string).
inline void cell(std::string& out, const std::string& text) {
  out += ' ';
  out += text;
  out += " |";
}

}  // namespace gaitlab::table
