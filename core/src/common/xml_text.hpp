// Text of the robot exporters' XML (urdf_export.cpp, mjcf_export.cpp) and of a study's
// index.html (study.cpp): numbers that read back as the same double, and text safe inside an
// attribute or an element.
#pragma once

#include <Eigen/Core>
#include <iomanip>
#include <sstream>
#include <string>

namespace gaitlab::xml {

// Every number with 17 significant digits: read back, it is the same double.
inline std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

inline std::string triple(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// Text as an XML (or HTML) attribute value or element content.
inline std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace gaitlab::xml
