// The number of operator new calls so far in this test program (see allocation_counter.cc).
// Engines that allocate with malloc directly are not counted.
#pragma once

namespace gaitlab::testing {
long allocation_count();
}  // namespace gaitlab::testing
