#include "tests/support/allocation_counter.h"

#include <cstdlib>
#include <new>

// Every operator new of the program comes here; malloc, calloc and realloc called from code
// linked into the test (Eigen's aligned_malloc included) reach the __wrap_ functions below
// through the linker's --wrap (see CMakeLists.txt).
namespace {
thread_local std::size_t allocations = 0;
thread_local int open_counters = 0;

void note() {
  if (open_counters > 0) ++allocations;
}
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  note();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  note();
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  note();
  return __real_realloc(p, size);
}
}

void* operator new(std::size_t size) {
  note();
  void* p = __real_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) {
  return operator new(size);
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

namespace gaitlab::testing {

AllocationCounter::AllocationCounter() : start_(allocations) {
  ++open_counters;
}
AllocationCounter::~AllocationCounter() {
  --open_counters;
}
std::size_t AllocationCounter::count() const {
  return allocations - start_;
}

}  // namespace gaitlab::testing
