// Validated parameter values handed to a plugin's create(), and typed accessors for them.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace gaitlab {

using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

// A map from parameter name to value. After validation every declared parameter is present,
// so the accessors throw std::out_of_range only on a programming error in the plugin.
class Params {
 public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }

  double real(const std::string& name) const { return get<double>(name); }
  std::int64_t integer(const std::string& name) const { return get<std::int64_t>(name); }
  bool boolean(const std::string& name) const { return get<bool>(name); }
  const std::string& text(const std::string& name) const { return get<std::string>(name); }
  const std::vector<double>& reals(const std::string& name) const {
    return get<std::vector<double>>(name);
  }

  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  template <typename T>
  const T& get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::out_of_range("parameter '" + name + "' is not set");
    const T* value = std::get_if<T>(&it->second);
    if (value == nullptr) throw std::out_of_range("parameter '" + name + "' has another type");
    return *value;
  }
  std::map<std::string, ParamValue> values_;
};

}  // namespace gaitlab
