#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab {

std::string Diagnostic::str() const {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  // append() rather than operator+: GCC 12 gives a false -Wrestrict on "x" + string.
  if (where.line > 0) {
    out.append(":").append(std::to_string(where.line));
    if (where.column > 0) out.append(":").append(std::to_string(where.column));
  }
  out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  out += message;
  return out;
}

void Diagnostics::error(SourceLocation where, std::string key_path, std::string message) {
  items_.push_back({std::move(where), std::move(key_path), std::move(message)});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

std::string Diagnostics::str() const {
  std::string out;
  for (const Diagnostic& d : items_) {
    if (!out.empty()) out += '\n';
    out += d.str();
  }
  return out;
}

InputError::InputError(Diagnostics diagnostics)
    : std::runtime_error(diagnostics.str()), diagnostics_(std::move(diagnostics)) {}

namespace {
Diagnostics single(SourceLocation where, std::string key_path, std::string message) {
  Diagnostics d;
  d.error(std::move(where), std::move(key_path), std::move(message));
  return d;
}
}  // namespace

InputError::InputError(SourceLocation where, std::string key_path, std::string message)
    : InputError(single(std::move(where), std::move(key_path), std::move(message))) {}

InputError::~InputError() = default;

}  // namespace gaitlab
