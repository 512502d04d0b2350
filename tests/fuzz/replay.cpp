// gaitlab_fuzz_replay [--must-load] TARGET FILE|FOLDER...: runs a fuzz target once over each
// kept input (the seed corpus and every input that ever crashed), in the ordinary test builds
// and under the sanitizers. Exit 0 when every input was handled; a crash fails the test by
// itself. With --must-load every input must also load (valid seeds that start being refused
// are a regression a crash test cannot see): exit 1 naming each one refused.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

int main(int argc, char** argv) {
  const bool must_load = argc > 1 && std::string(argv[1]) == "--must-load";
  const int first = must_load ? 2 : 1;
  if (argc < first + 2) {
    std::fprintf(stderr, "usage: %s [--must-load] TARGET FILE|FOLDER...\n", argv[0]);
    return 2;
  }
  const auto target = gaitlab::fuzz::target_named(argv[first]);
  if (target == nullptr) {
    std::fprintf(stderr, "unknown fuzz target '%s'\n", argv[first]);
    return 2;
  }
  std::vector<std::filesystem::path> inputs;
  for (int i = first + 1; i < argc; ++i) {
    if (std::filesystem::is_directory(argv[i])) {
      for (const auto& e : std::filesystem::directory_iterator(argv[i]))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else {
      inputs.emplace_back(argv[i]);
    }
  }
  std::sort(inputs.begin(), inputs.end());
  int refused = 0;
  for (const auto& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    const bool loaded = target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (must_load && !loaded) {
      std::fprintf(stderr, "%s: refused, but it must load\n", path.c_str());
      ++refused;
    }
  }
  std::printf("%s: %zu inputs handled%s\n", argv[first], inputs.size(),
              must_load ? (refused == 0 ? ", every one loaded" : "") : "");
  return inputs.empty() || refused > 0 ? 1 : 0;
}
