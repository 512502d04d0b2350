// Deliberately broken modules for loader tests; one compile definition picks the defect.
#include <cstddef>

#include "gaitlab/plugin/abi.hpp"

namespace {
void* create(const gaitlab::Params&) {
  return nullptr;
}
void destroy(void*) {}

#if defined(FIXTURE_BAD_DEFAULT)
constexpr gaitlab::ParamSpec kParams[] = {
    {"ratio", gaitlab::ParamType::Real, "2.0", 0.0, 1.0, "", "default above its maximum", nullptr}};
constexpr const gaitlab::ParamSpec* kParamsPtr = kParams;
constexpr std::uint32_t kParamCount = 1;
#else
constexpr const gaitlab::ParamSpec* kParamsPtr = nullptr;
constexpr std::uint32_t kParamCount = 0;
#endif

#ifndef FIXTURE_MAGIC
#define FIXTURE_MAGIC ::gaitlab::kPluginMagic
#endif
#ifndef FIXTURE_ABI
#define FIXTURE_ABI ::gaitlab::kPluginAbiVersion
#endif
#ifndef FIXTURE_SIZE
#define FIXTURE_SIZE sizeof(::gaitlab::PluginDescriptor)
#endif
#ifndef FIXTURE_BUILD_ABI
#define FIXTURE_BUILD_ABI ::gaitlab::kBuildAbi
#endif
#ifndef FIXTURE_COMMAND_MODE
#define FIXTURE_COMMAND_MODE ::gaitlab::CommandMode::None
#endif
#ifndef FIXTURE_TYPE
#define FIXTURE_TYPE "gait.broken"
#endif

constexpr gaitlab::PluginDescriptor kDescriptor{FIXTURE_MAGIC,
                                                FIXTURE_ABI,
                                                FIXTURE_SIZE,
                                                FIXTURE_BUILD_ABI,
                                                gaitlab::PluginKind::Gait,
                                                FIXTURE_TYPE,
                                                "0.0.1",
                                                "broken fixture",
                                                kParamsPtr,
                                                kParamCount,
                                                0,
                                                FIXTURE_COMMAND_MODE,
                                                nullptr,
                                                &create,
                                                &destroy};
}  // namespace

#if defined(FIXTURE_UNRESOLVED)
// Declared, never defined anywhere: opening the module with RTLD_NOW must fail.
extern "C" int gaitlab_fixture_function_that_does_not_exist();
extern "C" int gaitlab_fixture_use() {
  return gaitlab_fixture_function_that_does_not_exist();
}
#endif

#if !defined(FIXTURE_NO_ENTRY)
extern "C" __attribute__((visibility("default"))) const gaitlab::PluginDescriptor*
gaitlab_plugin_descriptor() {
  return &kDescriptor;
}
#else
extern "C" __attribute__((visibility("default"))) int gaitlab_not_the_entry_point() {
  return 1;
}
#endif
