// One evolution over the processes of an MPI job: `mpirun -np N evolve ...`. Rank 0 is the
// evolve program as it is without MPI (flags, run folder, optimizer, checkpoints, progress
// line) whose Evaluator hands the genomes out; every other rank serves it. So:
// - The other ranks never read the command line or the run folder: rank 0 sends them the robot
//   file's bytes, the backend and the resolved config, which is why a run resumes with any N,
//   also N = 1 without mpirun.
// - Work goes out in small blocks on request (a rank's thread count of genomes; rank 0's own
//   threads take blocks from the same queue), so a slow rank, or stand-stage episodes that end
//   at a fall, leave no rank idle for long. A genome's fitness depends only on the run seed,
//   generation and index (evolution/evaluator.h), so the run is bit-identical for every N and
//   thread count.
// - A generation whose results do not all come within the timeout ends the run: rank 0 names
//   the ranks it waits for and aborts the job (MPI_Abort); the checkpoint of the last whole
//   generation is in the folder, as after any kill.
// - A signal caught by util/interrupt.h (mpirun's SIGTERM, a second after Ctrl-C and a second
//   before its SIGKILL) ends every rank's episodes within a control step: the ranks say so
//   (kInterrupted), rank 0 drops the generation (evolution/run.cc) and every rank ends without
//   MPI_Finalize, which would wait on the sleeping mpirun.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "evolution/run.h"

namespace gaitlab::mpi {

// The MPI job this process belongs to: MPI_Init on construction, MPI_Finalize at end() (or
// MPI_Abort after a fault). evolve makes one only when mpirun (or srun) started it, so that
// without mpirun it never touches MPI.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();  // end(0) if not ended
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  const std::string& host() const { return host_; }

  // A rank stopped answering: the job cannot end in order, and end() aborts it.
  void fault() { faulted_ = true; }
  bool faulted() const { return faulted_; }
  // How long rank 0 waits for another rank's answer (set by MpiEvaluatorFactory).
  void set_timeout(std::chrono::duration<double> timeout) { timeout_ = timeout; }

  // Ends the job, returning `code`. On rank 0: tells every other rank to stop, waits for each
  // to say so, and finalizes; after a fault, or when a rank does not answer, it aborts the
  // whole job instead (mpirun then ends every process and prints its own notice).
  int end(int code);

 private:
  void say_goodbye();

  int rank_ = 0;
  int size_ = 1;
  std::string host_;
  bool faulted_ = false;
  bool ended_ = false;
  std::chrono::duration<double> timeout_{600.0};
};

// The life of a rank other than 0: builds the run's evaluator from rank 0's setup, scores the
// blocks it is given until rank 0 says stop. Returns the process's exit code.
int serve(Session& session);

// Rank 0's evaluators: each hands genomes out to every rank, rank 0's own threads included,
// and waits at most `timeout` for a generation's results (and for each rank's setup).
class MpiEvaluatorFactory : public EvaluatorFactory {
 public:
  MpiEvaluatorFactory(Session& session, std::chrono::duration<double> timeout);
  std::unique_ptr<Evaluator> make(const EvaluatorInputs& inputs) override;

 private:
  Session& session_;
  std::chrono::duration<double> timeout_;
};

}  // namespace gaitlab::mpi
