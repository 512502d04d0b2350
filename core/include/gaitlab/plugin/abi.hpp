// The binary handshake between the gaitlab core and a plugin module.
//
// Each module exports one extern "C" function, gaitlab_plugin_descriptor(), that returns a
// pointer to a constant descriptor. The loader reads magic, ABI version and descriptor size
// first (those three fields never move) and only then looks at anything else, so a module
// built against another gaitlab is refused before any of its code runs.
#pragma once

#include <cstdint>

namespace gaitlab {

class Params;

inline constexpr std::uint32_t kPluginMagic = 0x4C544147u;  // "GATL" in memory order
// Bump on any change to the descriptor, ParamSpec or a plugin interface's virtual table.
// 2: Analyser::finish takes the sink (events still open at the end are raised); StepView
// carries the planned leg phases.
inline constexpr std::uint32_t kPluginAbiVersion = 2;

enum class PluginKind : std::uint32_t {
  Physics = 1,
  Terrain = 2,
  Gait = 3,
  Controller = 4,
  Analyser = 5,
};

enum class ParamType : std::uint32_t {
  Real = 1,     // double; min/max apply
  Integer = 2,  // 64-bit signed; min/max apply
  Boolean = 3,
  String = 4,
  Choice = 5,    // one of `choices`, a '|'-separated list
  RealList = 6,  // a YAML sequence of doubles; min/max apply to each element
  Path = 7,      // a file path, resolved relative to the config file by the core
};

// One declared parameter. All fields are constant data so a descriptor needs no
// static initialiser. `default_value` is YAML text ("0.5", "true", "[0, 0]"), or nullptr
// for a parameter the config must give.
struct ParamSpec {
  const char* name;
  ParamType type;
  const char* default_value;
  double min;
  double max;
  const char* unit;
  const char* doc;
  const char* choices;
};

struct PluginDescriptor {
  std::uint32_t magic;
  std::uint32_t abi_version;
  std::uint32_t descriptor_size;
  PluginKind kind;
  const char* type_name;  // "kind.name", e.g. "gait.wave"
  const char* version;    // the plugin's own version, e.g. "1.0.0"
  const char* summary;    // one line
  const ParamSpec* params;
  std::uint32_t param_count;
  // Returns a pointer to the kind's interface (gaitlab::Gait* for a gait, ...). Params have
  // been validated against the schema before this is called. May throw std::exception.
  void* (*create)(const Params& params);
  void (*destroy)(void* object);
};

const char* to_string(PluginKind kind);

}  // namespace gaitlab

#define GAITLAB_PLUGIN_ENTRY_SYMBOL "gaitlab_plugin_descriptor"
