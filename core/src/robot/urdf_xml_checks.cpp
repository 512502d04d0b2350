#include "urdf_xml_checks.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab::urdf_detail {
namespace {

bool is_number_attribute(const std::string& element, const std::string& attribute) {
  static const std::set<std::string> numeric = {
      "xyz",    "rpy",      "ixx",     "ixy",      "ixz",  "iyy",   "iyz",
      "izz",    "value",    "radius",  "length",   "size", "lower", "upper",
      "effort", "velocity", "damping", "friction", "scale"};
  return numeric.count(attribute) > 0 && element != "robot";
}

// No number of a robot needs more than this magnitude (m, kg, kg m^2, rad, N m, rad/s); past
// it their products overflow in the dynamics.
constexpr double kLargestNumber = 1e9;

// Whether an attribute's numbers include a NaN, an infinity or a magnitude past
// kLargestNumber.
bool holds_non_finite(const std::string& value) {
  std::istringstream in(value);
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end != word.c_str() && !(std::abs(v) <= kLargestNumber)) return true;
  }
  return false;
}

void check_element(const TiXmlElement* e, const std::string& path, ElementLines& lines,
                   Diagnostics& d, int depth) {
  const std::string& tag = e->ValueStr();
  const SourceLocation where{path, e->Row(), e->Column()};
  if (tag.rfind("xacro:", 0) == 0) {
    d.error(where, "<" + tag + ">",
            "is a xacro element: this file is a xacro template, not a URDF; run "
            "`xacro in.urdf.xacro > out.urdf` first and load out.urdf");
    return;  // one message per template is enough
  }
  const char* name = e->Attribute("name");
  if (depth == 1 && tag == "link" && name != nullptr) lines.link[name] = e->Row();
  if (depth == 1 && tag == "joint" && name != nullptr) lines.joint[name] = e->Row();
  if (tag == "mimic") {
    const TiXmlElement* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
    const char* joint = parent ? parent->Attribute("name") : nullptr;
    d.error(where, std::string("joint '") + (joint ? joint : "?") + "' <mimic>",
            "mimic joints are not supported: a leg's joints are each driven on their own; "
            "remove the <mimic> element (the joint then moves freely) or make it fixed");
  }
  for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    if (is_number_attribute(tag, a->Name()) && holds_non_finite(a->ValueStr())) {
      d.error(where,
              "<" + tag + (name ? " name='" + std::string(name) + "'" : std::string()) + "> " +
                  a->Name(),
              "'" + a->ValueStr() + "' is not a finite number of at most 1e9");
    }
  }
  for (const TiXmlElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    check_element(c, path, lines, d, depth + 1);
  }
}

// urdfdom hangs every joint's child link under its parent by shared pointers: a joint whose
// parent is its own child, or joints that close a loop, make a cycle of them that urdfdom
// never frees (and no loop is a URDF: links form a tree). Found here, named at the joint
// that closes the loop, before urdfdom reads the file.
void check_links_form_no_loop(const TiXmlElement* robot, const std::string& path, Diagnostics& d) {
  struct Joint {
    std::string name, parent, child;
    SourceLocation where;
  };
  std::vector<Joint> joints;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (parent_link == nullptr || child_link == nullptr) continue;  // urdfdom names what is missing
    const char* name = j->Attribute("name");
    joints.push_back(
        {name ? name : "?", parent_link, child_link, SourceLocation{path, j->Row(), j->Column()}});
  }
  // Kahn's pruning: drop links no remaining joint leads into, with their joints, until none
  // is left; whatever remains has a parent among the remaining links, so walking up parents
  // from any of them comes back round a loop.
  std::map<std::string, int> parents;  // remaining joints into each link
  for (const Joint& j : joints) {
    parents[j.parent];
    ++parents[j.child];
  }
  std::vector<std::string> free_links;
  for (const auto& [link, count] : parents) {
    if (count == 0) free_links.push_back(link);
  }
  std::multimap<std::string, const Joint*> joints_from;
  for (const Joint& j : joints) joints_from.emplace(j.parent, &j);
  while (!free_links.empty()) {
    const std::string link = free_links.back();
    free_links.pop_back();
    parents.erase(link);
    const auto [first, last] = joints_from.equal_range(link);
    for (auto it = first; it != last; ++it) {
      if (--parents[it->second->child] == 0) free_links.push_back(it->second->child);
    }
  }
  if (parents.empty()) return;
  std::map<std::string, const Joint*> joint_into;  // a remaining parent joint of each link
  for (const Joint& j : joints) {
    if (parents.count(j.parent) && parents.count(j.child)) joint_into[j.child] = &j;
  }
  std::set<std::string> seen;
  std::string start = parents.begin()->first;
  while (seen.insert(start).second) start = joint_into.at(start)->parent;  // ends on the loop
  const Joint& closing = *joint_into.at(start);
  if (closing.parent == closing.child) {
    d.error(closing.where, "joint '" + closing.name + "'",
            "its parent and child are the same link '" + start + "'; a joint connects two links");
    return;
  }
  // The loop parent to child, from the closing joint's child round to it again.
  std::vector<std::string> ancestors;  // start's parent, its parent, ... round to start
  for (std::string at = closing.parent; at != start; at = joint_into.at(at)->parent) {
    ancestors.push_back(at);
  }
  std::string chain = start;
  for (auto it = ancestors.rbegin(); it != ancestors.rend(); ++it) chain += " -> " + *it;
  d.error(closing.where, "joint '" + closing.name + "'",
          "closes a loop of links (" + chain + " -> " + start +
              "); a URDF's links form a tree: each link has one parent joint, and a closed chain "
              "cannot be built; break the loop or remove the joint");
}

// TinyXML parses (and check_element walks) recursively, one call per nesting level: a file
// nested absurdly deep would overflow the stack. A URDF nests a handful of levels; refuse
// anything past kMaxDepth before either sees it. Counts tags the cheap way: "<x" opens
// (unless it ends "/>"), "</" closes; comments, declarations and CDATA are skipped.
constexpr int kMaxDepth = 100;

void check_depth(const std::string& text, const std::string& path) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<' || i + 1 >= text.size()) continue;
    const char next = text[i + 1];
    if (text.compare(i, 4, "<!--") == 0 || text.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t end = text.find(next == '!' && text[i + 2] == '-' ? "-->" : "]]>", i);
      if (end == std::string::npos) return;  // unterminated: the parser says so
      line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                          text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
      i = end;
      continue;
    }
    if (next == '!' || next == '?') continue;
    if (next == '/') {
      --depth;
      continue;
    }
    const std::size_t end = text.find('>', i);
    if (end == std::string::npos) return;  // truncated: the parser says so, with its place
    if (text[end - 1] == '/') continue;    // <empty/>
    if (++depth > kMaxDepth) {
      throw InputError(
          SourceLocation{path, line, 0}, "",
          "not a URDF: elements nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
  }
}

}  // namespace

ElementLines check_xml(const std::string& text, const std::string& path) {
  check_depth(text, path);
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw InputError(SourceLocation{path, doc.ErrorRow(), doc.ErrorCol()}, "",
                     std::string("not a URDF: the XML does not parse (") + doc.ErrorDesc() +
                         "); is the file cut short, or not XML at all?");
  }
  const TiXmlElement* root = doc.RootElement();
  if (root == nullptr || root->ValueStr() != "robot") {
    throw InputError(SourceLocation{path, root ? root->Row() : 1, root ? root->Column() : 1}, "",
                     "not a URDF: the top element must be <robot>");
  }
  Diagnostics d;
  ElementLines lines;
  check_element(root, path, lines, d, 0);
  check_links_form_no_loop(root, path, d);
  if (!d.empty()) throw InputError(std::move(d));
  return lines;
}

}  // namespace gaitlab::urdf_detail
