// The error of the learning area: a config, a learner state or a policy that cannot be used.
#pragma once

#include "util/error.h"

namespace gaitlab {

class LearnError : public Error {
 public:
  using Error::Error;
};

}  // namespace gaitlab
