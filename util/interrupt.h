// Ctrl-C (SIGINT) and SIGTERM turned into an exception where a program can stop cleanly. A
// signal handler may do next to nothing (set a flag), so the work asks the flag between its
// steps (render: between frames, and between control steps of the episodes it records) and
// throws; the stack unwinds and every temporary file is removed on the way, so an interrupted
// program leaves the folder as it found it.
#pragma once

#include "util/error.h"

namespace gaitlab {

class InterruptedError : public Error {
 public:
  using Error::Error;
};

// While one exists, SIGINT and SIGTERM set the flag instead of ending the process. The handler
// puts both back to their default action, so a second signal ends the process at once.
class CatchInterrupts {
 public:
  CatchInterrupts();
  ~CatchInterrupts();
  CatchInterrupts(const CatchInterrupts&) = delete;
  CatchInterrupts& operator=(const CatchInterrupts&) = delete;
};

// Whether a signal came while a CatchInterrupts existed.
bool interrupted();
// Throws InterruptedError ("interrupted by SIGINT", or SIGTERM) once a signal came.
void throw_if_interrupted();

}  // namespace gaitlab
