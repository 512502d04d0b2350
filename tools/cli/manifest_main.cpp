// gaitlab-manifest MODULE: writes MODULE.manifest, what the module offers, so that plugin
// discovery reads it instead of opening the module (gaitlab/plugin/loader.hpp). Run at build
// time by gaitlab_add_plugin on every module it builds.
#include <cstdio>
#include <exception>

#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plugin/loader.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gaitlab-manifest MODULE.so\n");
    return 2;
  }
  try {
    gaitlab::write_file_atomically(gaitlab::manifest_path(argv[1]),
                                   gaitlab::make_manifest(argv[1]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
