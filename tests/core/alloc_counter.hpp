// Counts the heap allocations of the test binary (malloc and operator new are replaced in
// alloc_counter.cpp), to check that kernels meant to be allocation-free are.
#pragma once

namespace gaitlab::test {
long allocation_count();
// Whether malloc itself is counted (not under a sanitizer, whose runtime owns it): only then
// is an Eigen heap matrix seen.
bool counts_malloc();
}  // namespace gaitlab::test
