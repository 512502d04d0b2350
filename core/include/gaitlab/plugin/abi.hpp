// The binary handshake between the gaitlab core and a plugin module.
//
// Each module exports one extern "C" function, gaitlab_plugin_descriptor(), that returns a
// pointer to a constant descriptor. The loader reads magic, ABI version, descriptor size and
// build ABI first (those four fields never move) and only then looks at anything else, so a
// module built against another gaitlab, another standard library or another Eigen layout is
// refused before any of its code runs.
//
// A plugin is C++ on both sides: its objects take and return std::string, std::vector and
// Eigen types by reference. That is safe only when both sides agree on the standard
// library's ABI and on Eigen's version and alignment, which is what the build ABI tag says.
// The compiler itself need not match: GCC and Clang share the Itanium C++ ABI on Linux.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace gaitlab {

class Params;
class RobotModel;

inline constexpr std::uint32_t kPluginMagic = 0x4C544147u;  // "GATL" in memory order
// Bump on any change to the descriptor, ParamSpec, a plugin interface's virtual table or any
// struct passed across it (RobotModel, RobotState, Heightfield, Params, JointCommand,
// JointTargets, StepView, AnalysisContext, Event, SummarySection, ...).
// 2: Analyser::finish takes the sink (events still open at the end are raised); StepView
// carries the planned leg phases.
// 3: the build ABI tag; capabilities, command mode and channels are descriptor data;
// Gait::phases takes an optional reference, AnalysisContext::terrain a reference; StepView
// carries the run's arrival.
// 4: JointModel and BodyModel carry the robot file's visuals (for the replay page).
// 5: StepView carries the measured posture's leg frames and centre of mass.
// 6: LegModel carries the closed-form inverse kinematics' constants (parallel_pair).
// 7: JointModel carries the servo's inertias and load (ServoDerivation); servo_gains takes
// the physics step.
// 8: Event carries its numbers (values: events.csv's typed columns); JointModel its dry
// friction.
// 9: JointTargets carries the planned joint torques (tau), JointCommand a servo's feed-forward.
inline constexpr std::uint32_t kPluginAbiVersion = 9;

#define GAITLAB_ABI_STRING_(x) #x
#define GAITLAB_ABI_STRING(x) GAITLAB_ABI_STRING_(x)
#if defined(_GLIBCXX_RELEASE)
#define GAITLAB_ABI_STDLIB                                                            \
  "libstdc++ " GAITLAB_ABI_STRING(_GLIBCXX_RELEASE) " cxx11-abi " GAITLAB_ABI_STRING( \
      _GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define GAITLAB_ABI_STDLIB "libc++ " GAITLAB_ABI_STRING(_LIBCPP_VERSION)
#else
#define GAITLAB_ABI_STDLIB "unknown standard library"
#endif
// What the two sides of a plugin must agree on beyond gaitlab's own ABI version, as text
// (a mismatch is reported with both tags): the standard library and its ABI, Eigen's
// version and its alignment settings (a fixed-size Eigen member is laid out by them).
inline constexpr const char* kBuildAbi =
    GAITLAB_ABI_STDLIB ", Eigen " GAITLAB_ABI_STRING(EIGEN_WORLD_VERSION) "." GAITLAB_ABI_STRING(
        EIGEN_MAJOR_VERSION) "." GAITLAB_ABI_STRING(EIGEN_MINOR_VERSION) " align " GAITLAB_ABI_STRING(EIGEN_MAX_ALIGN_BYTES) "/" GAITLAB_ABI_STRING(EIGEN_MAX_STATIC_ALIGN_BYTES);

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

// A channel an analyser records: name and unit, as in timeseries.csv's header.
struct ChannelSpec {
  std::string name;
  std::string unit;
};
// An analyser's channels for these params on this robot, in the order prepare() declares them.
using ChannelDeclarer = std::vector<ChannelSpec> (*)(const Params& params, const RobotModel& robot);

// What a controller's compute() fills in a JointCommand (JointCommand::Mode). None: the
// descriptor is not a controller's.
enum class CommandMode : std::uint32_t { None = 0, Torque = 1, PositionServo = 2 };

// Everything the core knows of a plugin without creating one: validation reads only this.
struct PluginDescriptor {
  std::uint32_t magic;
  std::uint32_t abi_version;
  std::uint32_t descriptor_size;
  const char* build_abi;  // kBuildAbi as the module was compiled
  PluginKind kind;
  const char* type_name;  // "kind.name", e.g. "gait.wave"
  const char* version;    // the plugin's own version, e.g. "1.0.0"
  const char* summary;    // one line
  const ParamSpec* params;
  std::uint32_t param_count;
  std::uint32_t capabilities;        // physics: the Capability bits it offers; else 0
  CommandMode command_mode;          // controller: what compute() produces; else None
  ChannelDeclarer declare_channels;  // analyser: its channels; else nullptr
  // Returns a pointer to the kind's interface (gaitlab::Gait* for a gait, ...). Params have
  // been validated against the schema before this is called. May throw std::exception.
  void* (*create)(const Params& params);
  void (*destroy)(void* object);
};

const char* to_string(PluginKind kind);

}  // namespace gaitlab

#define GAITLAB_PLUGIN_ENTRY_SYMBOL "gaitlab_plugin_descriptor"
