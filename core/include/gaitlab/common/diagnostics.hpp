// Error reports that name the file, the place (line:column, 1-based) and the key path.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace gaitlab {

struct SourceLocation {
  std::string file;  // a path, or "--set" for a command-line override
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
};

struct Diagnostic {
  SourceLocation where;
  std::string key_path;  // e.g. "gait.params.duty_factor"; may be empty
  std::string message;
  // "configs/x.yaml:12:7: gait.params.duty_factor: 1.4 is above the maximum 1.0"
  std::string str() const;
};

// Collects every error found in one pass so a user sees all of them at once.
class Diagnostics {
 public:
  void error(SourceLocation where, std::string key_path, std::string message);
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  void append(const Diagnostics& other);
  std::string str() const;  // one line per error

 private:
  std::vector<Diagnostic> items_;
};

// Thrown when a file (config, robot, terrain) is invalid; what() lists every error.
// Plugins throw it too: its destructor is defined in the core on purpose, so an exception
// thrown by a module that is unloaded while the exception unwinds is still destroyed by code
// that remains mapped (an inline destructor would be the module's own hidden copy).
class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostics diagnostics);
  InputError(SourceLocation where, std::string key_path, std::string message);
  InputError(const InputError&) = default;
  InputError& operator=(const InputError&) = default;
  ~InputError() override;
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

}  // namespace gaitlab
