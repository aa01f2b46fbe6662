// A config reader's errors in its area's own type: the shared readers (util/toml_table.h,
// util/schema.h) throw TomlError and SettingError, and evolve's and learn's configs report
// either as their own error (ConfigError, LearnError) with the same text.
#pragma once

#include "util/schema.h"
#include "util/toml_table.h"

namespace gaitlab {

template <class AreaError, class Read>
auto with_error_type(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const TomlError& e) {
    throw AreaError(e.what());
  } catch (const SettingError& e) {
    throw AreaError(e.what());
  }
}

}  // namespace gaitlab
