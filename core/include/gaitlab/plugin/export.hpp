// What a plugin's source includes to declare its parameters and export its descriptor.
//
//   constexpr gaitlab::ParamSpec kParams[] = {
//       gaitlab::real_param("duty_factor", "0.8333", 0.5, 1.0, "", "share of the cycle on the
//       ground"),
//   };
//   GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, MyGait, "gait.mine", "1.0.0", "one line", kParams)
//
// A plugin without parameters passes gaitlab::kNoParams. The class also states, as static
// members the macro reads into the descriptor (a missing one is a compile error):
//   physics backend: static constexpr std::uint32_t kCapabilities  (physics_backend.hpp)
//   controller:      static constexpr gaitlab::CommandMode kCommandMode  (controller.hpp)
//   analyser:        static std::vector<gaitlab::ChannelSpec> channels(params, robot)
//                                                                      (analyser.hpp)
//
// The descriptor is constant data: no static initialiser runs when the module is opened.
//
// Lifetimes: what a plugin's methods receive by reference (the RobotModel, the Heightfield,
// the AnalysisContext) outlives the plugin object: the core creates plugins after the robot
// and terrain exist and destroys them before. A per-step argument (RobotState, StepView,
// JointTargets) is valid only during the call; copy what must be kept.
#pragma once

#include <concepts>
#include <limits>
#include <span>

#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/kinds.hpp"
#include "gaitlab/plugin/params.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/plugin/terrain_source.hpp"

namespace gaitlab {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();
// The schema of a plugin without parameters.
inline constexpr std::span<const ParamSpec> kNoParams{};

constexpr ParamSpec real_param(const char* name, const char* default_value, double min, double max,
                               const char* unit, const char* doc) {
  return {name, ParamType::Real, default_value, min, max, unit, doc, nullptr};
}
constexpr ParamSpec integer_param(const char* name, const char* default_value, double min,
                                  double max, const char* doc) {
  return {name, ParamType::Integer, default_value, min, max, "", doc, nullptr};
}
constexpr ParamSpec bool_param(const char* name, const char* default_value, const char* doc) {
  return {name, ParamType::Boolean, default_value, 0, 0, "", doc, nullptr};
}
constexpr ParamSpec string_param(const char* name, const char* default_value, const char* doc) {
  return {name, ParamType::String, default_value, 0, 0, "", doc, nullptr};
}
constexpr ParamSpec choice_param(const char* name, const char* default_value, const char* choices,
                                 const char* doc) {
  return {name, ParamType::Choice, default_value, 0, 0, "", doc, choices};
}
constexpr ParamSpec real_list_param(const char* name, const char* default_value, double min,
                                    double max, const char* unit, const char* doc) {
  return {name, ParamType::RealList, default_value, min, max, unit, doc, nullptr};
}
constexpr ParamSpec path_param(const char* name, const char* default_value, const char* doc) {
  return {name, ParamType::Path, default_value, 0, 0, "", doc, nullptr};
}

namespace plugin_detail {

template <class Interface, class Class>
void* create(const Params& params) {
  return static_cast<Interface*>(new Class(params));
}
template <class Interface>
void destroy(void* object) {
  delete static_cast<Interface*>(object);
}

template <class Class>
std::vector<ChannelSpec> declare_channels(const Params& params, const RobotModel& robot) {
  return Class::channels(params, robot);
}

// The descriptor data a class of kind K states (export.hpp's header says which).
template <PluginKind K, class Class>
constexpr std::uint32_t capabilities_of() {
  if constexpr (K == PluginKind::Physics) {
    static_assert(
        requires { Class::kCapabilities; },
        "a physics backend states static constexpr std::uint32_t kCapabilities");
    return Class::kCapabilities;
  } else {
    return 0;
  }
}
template <PluginKind K, class Class>
constexpr CommandMode command_mode_of() {
  if constexpr (K == PluginKind::Controller) {
    static_assert(
        requires { Class::kCommandMode; },
        "a controller states static constexpr gaitlab::CommandMode kCommandMode");
    return Class::kCommandMode;
  } else {
    return CommandMode::None;
  }
}
template <PluginKind K, class Class>
constexpr ChannelDeclarer channels_of() {
  if constexpr (K == PluginKind::Analyser) {
    static_assert(
        requires(const Params& p, const RobotModel& r) {
          { Class::channels(p, r) } -> std::same_as<std::vector<ChannelSpec>>;
        },
        "an analyser states static std::vector<gaitlab::ChannelSpec> channels(params, robot)");
    return &declare_channels<Class>;
  } else {
    return nullptr;
  }
}

}  // namespace plugin_detail
}  // namespace gaitlab

#define GAITLAB_PLUGIN(KIND, CLASS, TYPE_NAME, VERSION, SUMMARY, PARAMS)               \
  extern "C" __attribute__((visibility("default"))) const ::gaitlab::PluginDescriptor* \
  gaitlab_plugin_descriptor() {                                                        \
    using GaitlabInterface = ::gaitlab::InterfaceOf<KIND>::type;                       \
    static constexpr std::span<const ::gaitlab::ParamSpec> kGaitlabParams{PARAMS};     \
    static constexpr ::gaitlab::PluginDescriptor kGaitlabDescriptor{                   \
        ::gaitlab::kPluginMagic,                                                       \
        ::gaitlab::kPluginAbiVersion,                                                  \
        sizeof(::gaitlab::PluginDescriptor),                                           \
        ::gaitlab::kBuildAbi,                                                          \
        KIND,                                                                          \
        TYPE_NAME,                                                                     \
        VERSION,                                                                       \
        SUMMARY,                                                                       \
        kGaitlabParams.data(),                                                         \
        static_cast<std::uint32_t>(kGaitlabParams.size()),                             \
        ::gaitlab::plugin_detail::capabilities_of<KIND, CLASS>(),                      \
        ::gaitlab::plugin_detail::command_mode_of<KIND, CLASS>(),                      \
        ::gaitlab::plugin_detail::channels_of<KIND, CLASS>(),                          \
        &::gaitlab::plugin_detail::create<GaitlabInterface, CLASS>,                    \
        &::gaitlab::plugin_detail::destroy<GaitlabInterface>};                         \
    return &kGaitlabDescriptor;                                                        \
  }
