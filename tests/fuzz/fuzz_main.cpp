// libFuzzer's entry point for one target, chosen at compile time (GAITLAB_FUZZ_TARGET).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static_cast<void>(gaitlab::fuzz::GAITLAB_FUZZ_TARGET(data, size));
  return 0;
}
