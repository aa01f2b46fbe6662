#pragma once

#include "util/error.h"

namespace gaitlab {

// A search's config, robot or run folder is unusable.
class SearchError : public Error {
 public:
  using Error::Error;
};

}  // namespace gaitlab
