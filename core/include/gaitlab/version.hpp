#pragma once

namespace gaitlab {
// The core library's version, e.g. "0.1.0".
const char* version();
}  // namespace gaitlab
