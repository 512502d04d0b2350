// Each plugin kind's interface: the one table from which the export macro finds the interface
// a kind's class implements (InterfaceOf) and the loader the kind an interface is of (kind_of).
#pragma once

#include <cstddef>
#include <type_traits>

#include "gaitlab/plugin/abi.hpp"

namespace gaitlab {

class PhysicsBackend;
class TerrainSource;
class Gait;
class Controller;
class Analyser;

template <PluginKind K>
struct InterfaceOf;
template <>
struct InterfaceOf<PluginKind::Physics> {
  using type = PhysicsBackend;
};
template <>
struct InterfaceOf<PluginKind::Terrain> {
  using type = TerrainSource;
};
template <>
struct InterfaceOf<PluginKind::Gait> {
  using type = Gait;
};
template <>
struct InterfaceOf<PluginKind::Controller> {
  using type = Controller;
};
template <>
struct InterfaceOf<PluginKind::Analyser> {
  using type = Analyser;
};

namespace plugin_detail {
template <class Interface, PluginKind... Kinds>
constexpr PluginKind kind_among() {
  static_assert((std::is_same_v<Interface, typename InterfaceOf<Kinds>::type> || ...),
                "not a plugin interface");
  constexpr PluginKind kinds[] = {Kinds...};
  constexpr bool is_it[] = {std::is_same_v<Interface, typename InterfaceOf<Kinds>::type>...};
  for (std::size_t i = 0; i < sizeof...(Kinds); ++i) {
    if (is_it[i]) return kinds[i];
  }
  return PluginKind{};
}
}  // namespace plugin_detail

// The kind whose interface is `Interface`, read back from the table above.
template <class Interface>
constexpr PluginKind kind_of() {
  return plugin_detail::kind_among<Interface, PluginKind::Physics, PluginKind::Terrain,
                                   PluginKind::Gait, PluginKind::Controller,
                                   PluginKind::Analyser>();
}

}  // namespace gaitlab
