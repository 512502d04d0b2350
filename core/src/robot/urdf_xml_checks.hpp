// The checks on a URDF's XML itself, before liburdfdom reads it: it parses, its top element
// is <robot>, numbers are numbers (finite, not absurd), the links form a tree, the nesting is
// not deep; every finding at its line and column.
#pragma once

#include <map>
#include <string>

namespace gaitlab::urdf_detail {

// Lines of every <link> and <joint> by name, for messages about them.
struct ElementLines {
  std::map<std::string, int> link, joint;
};

// The lines of the URDF's links and joints, or an InputError listing what is wrong.
ElementLines check_xml(const std::string& text, const std::string& path);

}  // namespace gaitlab::urdf_detail
