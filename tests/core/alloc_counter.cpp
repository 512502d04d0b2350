#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_util.hpp"

// Counts every heap allocation of the test binary. Outside the sanitizers malloc, calloc,
// realloc and the aligned forms are replaced (the executable's definitions take precedence
// over glibc's for the whole process, libgaitlab_core included), so an Eigen heap matrix,
// which Eigen's aligned_malloc takes from malloc, is seen as well as operator new. Under a
// sanitizer its runtime owns malloc: only operator new is counted there.
namespace {
std::atomic<long> g_allocations{0};

void count() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace gaitlab::test {
long allocation_count() {
  return g_allocations.load(std::memory_order_relaxed);
}
bool counts_malloc() {
#ifdef GAITLAB_UNDER_SANITIZERS
  return false;
#else
  return true;
#endif
}
}  // namespace gaitlab::test

#ifndef GAITLAB_UNDER_SANITIZERS
// glibc's own allocator, under its internal names.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);
extern "C" void* __libc_memalign(std::size_t alignment, std::size_t size);

extern "C" void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
#endif

namespace {
// operator new takes its memory from malloc: counted there where malloc is, here otherwise.
void* counted_new(std::size_t n) {
#ifdef GAITLAB_UNDER_SANITIZERS
  count();
#endif
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

// Every replaceable form of operator new and delete is replaced together, so memory from
// any form of new is returned through the matching delete here (ASan checks the pairing).
void* operator new(std::size_t n) {
  if (void* p = counted_new(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_new(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
