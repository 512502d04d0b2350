// Counts the heap allocations of the test binary (operator new is replaced in
// alloc_counter.cpp), to check that kernels meant to be allocation-free are.
#pragma once

namespace gaitlab::test {
long allocation_count();
}
