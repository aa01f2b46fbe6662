// Counts heap allocations made by this thread while a scope is open (operator new is replaced
// for the whole test program in allocation_counter.cc), to check "no allocation" promises.
#pragma once

#include <cstddef>

namespace gaitlab::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace gaitlab::testing
