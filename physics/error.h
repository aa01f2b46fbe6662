// Errors with the facts in the message. Tests assert the message, not just that it threw.
#pragma once

#include <stdexcept>
#include <string>

namespace gaitlab {

// A simulation went wrong (a non-finite value, a call out of order).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gaitlab
