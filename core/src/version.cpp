#include "gaitlab/version.hpp"

namespace gaitlab {
const char* version() {
  return GAITLAB_VERSION;
}
}  // namespace gaitlab
