#include "evolution/mpi/mpi_evaluator.h"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "evolution/config.h"
#include "evolution/evaluator.h"
#include "evolution/mpi/wire.h"
#include "robots/loader.h"
#include "util/bytes.h"
#include "util/interrupt.h"

namespace gaitlab::mpi {

namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point after(std::chrono::duration<double> timeout) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
}

// "600 s", "2.5 s".
std::string seconds_text(std::chrono::duration<double> d) {
  const double s = d.count();
  std::ostringstream text;
  text << s << " s";
  return text.str();
}

// "rank 2 (on node07)".
std::string rank_name(int rank, const std::string& host) {
  return "rank " + std::to_string(rank) + (host.empty() ? "" : " (on " + host + ")");
}

// One evaluate() call: its genomes, which of them are handed out, the results so far. Shared
// by rank 0's MPI thread and the thread that evaluates blocks locally.
struct Job {
  Job(std::span<const Genome> genomes_, int generation_, Stage stage_, int first_index_)
      : genomes(genomes_),
        generation(generation_),
        stage(stage_),
        first_index(first_index_),
        results(genomes_.size()) {}

  const std::span<const Genome> genomes;
  const int generation;
  const Stage stage;
  const int first_index;

  std::mutex mutex;
  int next = 0;  // the first genome not handed out
  int done = 0;  // genomes whose results are in
  bool cancelled = false;
  std::exception_ptr local_error;
  std::vector<EpisodeResult> results;

  // The next block of at most `size` genomes: [from, from + count); count 0 when none is left.
  std::pair<int, int> take(int size) {
    const std::lock_guard lock(mutex);
    const int from = next;
    const int count = cancelled ? 0 : std::min(size, static_cast<int>(genomes.size()) - next);
    next += count;
    return {from, count};
  }
  void store(int from, std::vector<EpisodeResult> block) {
    const std::lock_guard lock(mutex);
    for (std::size_t i = 0; i < block.size(); ++i) {
      results[static_cast<std::size_t>(from) + i] = std::move(block[i]);
    }
    done += static_cast<int>(block.size());
  }
  void cancel() {
    const std::lock_guard lock(mutex);
    cancelled = true;
  }
  bool finished() {
    const std::lock_guard lock(mutex);
    return done == static_cast<int>(genomes.size()) || local_error != nullptr;
  }
};

// Another rank as rank 0 sees it.
struct Worker {
  int rank = 0;
  std::string host;
  int threads = 1;
  bool idle = false;  // its request for work waits at rank 0
  int from = 0;       // the block it evaluates, while not idle: [from, from + count) of the job
  int count = 0;
  std::string block;  // the block's message, kept until its send completes
  MPI_Request send = MPI_REQUEST_NULL;
};

class MpiEvaluator : public Evaluator {
 public:
  MpiEvaluator(Session& session, const EvaluatorInputs& inputs,
               std::chrono::duration<double> timeout);
  ~MpiEvaluator() override;

  int parameter_count() const override { return local_.parameter_count(); }
  int threads() const override { return local_.threads(); }
  std::string workers() const override;
  std::string exchange_summary() const override;
  std::vector<EpisodeResult> evaluate(std::span<const Genome> genomes, int generation, Stage stage,
                                      int first_index) override;

 private:
  void set_up(const EvaluatorInputs& inputs);
  void evaluate_locally(Job& job);
  void hand_out(Worker& worker, Job& job);
  void collect(Job& job);
  void take_results(const Message& message, Job& job);
  [[noreturn]] void fail(const Message& message);
  [[noreturn]] void lose(const Job& job);

  Session& session_;
  const std::chrono::duration<double> timeout_;
  PopulationEvaluator local_;
  std::string setup_;  // the setup message, and its sends to every rank
  std::vector<MPI_Request> setup_sends_;
  std::vector<Worker> workers_;  // ranks 1 .. N-1
  // What the exchange cost, for exchange_summary().
  int generations_ = 0;
  int last_generation_ = -1;
  std::uint64_t blocks_out_ = 0, bytes_out_ = 0, bytes_in_ = 0;
};

MpiEvaluator::MpiEvaluator(Session& session, const EvaluatorInputs& inputs,
                           std::chrono::duration<double> timeout)
    : session_(session),
      timeout_(timeout),
      local_(inputs.robot, inputs.backend, inputs.config, inputs.config.threads) {
  set_up(inputs);
}

MpiEvaluator::~MpiEvaluator() {
  // The messages must outlive their sends, which complete as soon as their ranks take them
  // (a rank given a block is waiting for it), also when the run ends by an error. After a fault
  // the job is aborted instead.
  if (session_.faulted()) return;
  MPI_Waitall(static_cast<int>(setup_sends_.size()), setup_sends_.data(), MPI_STATUSES_IGNORE);
  for (Worker& w : workers_) MPI_Wait(&w.send, MPI_STATUS_IGNORE);
}

// Sends every rank the run's setup and waits until each has built its evaluator (its kReady is
// also its first request for work).
void MpiEvaluator::set_up(const EvaluatorInputs& inputs) {
  setup_ =
      encode(Setup{inputs.robot_text, inputs.backend, to_toml(inputs.config), inputs.robot.hash,
                   config_hash(inputs.config), inputs.config.episode.start_from_text});
  setup_sends_.resize(static_cast<std::size_t>(session_.size() - 1));
  for (int w = 1; w < session_.size(); ++w) {
    MPI_Isend(setup_.data(), static_cast<int>(setup_.size()), MPI_BYTE, w, kSetup, MPI_COMM_WORLD,
              &setup_sends_[static_cast<std::size_t>(w - 1)]);
    workers_.emplace_back().rank = w;
  }
  const auto deadline = after(timeout_);
  for (int ready = 1; ready < session_.size(); ++ready) {
    const std::optional<Message> m = receive(MPI_ANY_SOURCE, deadline);
    if (!m) {
      session_.fault();
      throw EvolveError("not every rank was ready within " + seconds_text(timeout_) +
                        " of the start (--rank-timeout); nothing was written");
    }
    if (m->tag == kFailed) fail(*m);
    ByteReader r(m->bytes);
    Worker& w = workers_[static_cast<std::size_t>(m->source - 1)];
    w.threads = static_cast<int>(r.u32());
    w.host = r.str();
    w.idle = true;
  }
}

std::string MpiEvaluator::workers() const {
  int threads = local_.threads();
  for (const Worker& w : workers_) threads += w.threads;
  return std::to_string(session_.size()) + (session_.size() == 1 ? " process (" : " processes (") +
         std::to_string(threads) + (threads == 1 ? " thread)" : " threads)");
}

std::string MpiEvaluator::exchange_summary() const {
  if (generations_ == 0) return "";
  const auto per_generation = [&](std::uint64_t total) {
    return std::to_string((total + static_cast<std::uint64_t>(generations_ / 2)) /
                          static_cast<std::uint64_t>(generations_));
  };
  return "exchange over " + std::to_string(session_.size()) +
         " processes, per generation: " + per_generation(blocks_out_) + " blocks to other ranks, " +
         per_generation(bytes_out_) + " bytes sent, " + per_generation(bytes_in_) +
         " bytes received";
}

std::vector<EpisodeResult> MpiEvaluator::evaluate(std::span<const Genome> genomes, int generation,
                                                  Stage stage, int first_index) {
  if (generation != last_generation_) ++generations_;
  last_generation_ = generation;
  Job job(genomes, generation, stage, first_index);
  {
    std::jthread local([&] { evaluate_locally(job); });
    try {
      collect(job);
    } catch (...) {
      job.cancel();  // the local thread ends after its block
      throw;
    }
  }  // the local thread has ended
  if (job.local_error) std::rethrow_exception(job.local_error);
  return std::move(job.results);
}

// Hands out blocks on request until every result is in. Only the other ranks have a deadline: a
// local episode that never ends hangs the run as it would without MPI.
void MpiEvaluator::collect(Job& job) {
  for (Worker& w : workers_) {
    if (w.idle) hand_out(w, job);
  }
  const auto deadline = after(timeout_);
  const auto waited_for = [&] {
    return std::any_of(workers_.begin(), workers_.end(), [](const Worker& w) { return !w.idle; });
  };
  // A signal (mpirun's SIGTERM) drops the generation at once: mpirun's SIGKILL follows in a second.
  const auto finished = [&] { return job.finished() || interrupted(); };
  while (!job.finished()) {
    if (const std::optional<Message> m = receive(MPI_ANY_SOURCE, deadline, finished)) {
      take_results(*m, job);
    } else if (interrupted()) {
      throw_if_interrupted();
    } else if (Clock::now() >= deadline) {
      if (waited_for()) lose(job);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // for the local thread alone
    }
  }
}

// Rank 0's own threads take blocks of their count until none is left.
void MpiEvaluator::evaluate_locally(Job& job) {
  try {
    while (true) {
      const auto [from, count] = job.take(local_.threads());
      if (count == 0) return;
      job.store(from, local_.evaluate(job.genomes.subspan(from, count), job.generation, job.stage,
                                      job.first_index + from));
    }
  } catch (...) {
    const std::lock_guard lock(job.mutex);
    job.local_error = std::current_exception();
  }
}

// Gives `worker` the next block, or leaves its request waiting when the job has none left.
void MpiEvaluator::hand_out(Worker& worker, Job& job) {
  const auto [from, count] = job.take(worker.threads);
  worker.idle = count == 0;
  if (worker.idle) return;
  MPI_Wait(&worker.send, MPI_STATUS_IGNORE);  // done: the rank answered the block before
  worker.from = from;
  worker.count = count;
  worker.block = encode_block(job.generation, job.stage, job.first_index + from,
                              job.genomes.subspan(from, count));
  MPI_Isend(worker.block.data(), static_cast<int>(worker.block.size()), MPI_BYTE, worker.rank,
            kBlock, MPI_COMM_WORLD, &worker.send);
  ++blocks_out_;
  bytes_out_ += worker.block.size();
}

void MpiEvaluator::take_results(const Message& message, Job& job) {
  if (message.tag == kFailed) fail(message);
  Worker& w = workers_[static_cast<std::size_t>(message.source - 1)];
  if (message.tag == kInterrupted) {
    throw InterruptedError(rank_name(w.rank, w.host) + " was " + message.bytes);
  }
  const auto out_of_turn = [&] {
    session_.fault();
    return EvolveError(rank_name(w.rank, w.host) + " answered out of turn (message " +
                       std::to_string(message.tag) + ")");
  };
  if (message.tag != kResults || w.idle) throw out_of_turn();
  Results r = decode_results(message.bytes);
  if (r.first_index != job.first_index + w.from || static_cast<int>(r.results.size()) != w.count) {
    throw out_of_turn();
  }
  bytes_in_ += message.bytes.size();
  job.store(w.from, std::move(r.results));
  hand_out(w, job);
}

// A rank could not go on (its evaluator could not be built, or an episode threw): its message
// is the run's error, as the same error ends a single-process run.
void MpiEvaluator::fail(const Message& message) {
  const Worker& w = workers_[static_cast<std::size_t>(message.source - 1)];
  throw EvolveError(rank_name(w.rank, w.host) + ": " + message.bytes);
}

// The ranks that hold blocks of the job have not answered in time: the run's results are lost.
void MpiEvaluator::lose(const Job& job) {
  session_.fault();
  std::vector<std::string> late;
  for (const Worker& w : workers_) {
    if (!w.idle) late.push_back(rank_name(w.rank, w.host));
  }
  std::string names = late.front();
  for (std::size_t i = 1; i < late.size(); ++i) {
    names += (i + 1 == late.size() ? " and " : ", ") + late[i];
  }
  throw EvaluationLost(names + " sent no results for generation " + std::to_string(job.generation) +
                       " within " + seconds_text(timeout_) +
                       " (--rank-timeout): hung, or gone without mpirun noticing");
}

// A rank's evaluator, built from rank 0's setup: the same robot (its hash checked) and the same
// resolved config (its hash checked), so it scores every genome as rank 0 would.
struct RankEvaluator {
  RobotDescription robot;
  std::unique_ptr<PopulationEvaluator> evaluator;
};

std::unique_ptr<RankEvaluator> build(const Setup& setup) {
  auto out = std::make_unique<RankEvaluator>();
  out->robot = parse_robot(setup.robot_text, "rank 0's robot file");
  if (out->robot.hash != setup.robot_hash) {
    throw EvolveError("rank 0's robot file reads as another robot here");
  }
  EvolutionConfig config = parse_config(setup.config_toml, "rank 0's config");
  resolve_physics(config, out->robot);
  if (config_hash(config) != setup.config_hash) {
    throw EvolveError("rank 0's config reads as another config here");
  }
  config.episode.start_from_text = setup.start_from_text;
  out->evaluator =
      std::make_unique<PopulationEvaluator>(out->robot, setup.backend, config, config.threads);
  return out;
}

// After a failure a rank only waits to be told to stop (rank 0 ends the run).
int wait_for_quit(int code) {
  while (receive(0).tag != kQuit) {
  }
  send(0, kQuit, "");
  return code;
}

int fail_with(const std::exception& e) {
  send(0, kFailed, e.what());
  return wait_for_quit(1);
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  // Only the thread that called MPI_Init calls MPI (rank 0's evaluating threads never do).
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  prepare_polling();
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  host_.assign(name, static_cast<std::size_t>(length));
}

Session::~Session() {
  end(0);
}

int Session::end(int code) {
  if (ended_) return code;
  ended_ = true;
  std::cout.flush();
  std::cerr.flush();
  if (rank_ == 0 && !faulted_) say_goodbye();
  if (faulted_) MPI_Abort(MPI_COMM_WORLD, code != 0 ? code : 1);
  // MPI_Finalize waits on mpirun, which after a Ctrl-C sleeps until it kills every process a
  // second after its SIGTERM: a rank that the signal stopped ends without it (its files are
  // written and closed, its ranks told to quit), or the kill would end it first.
  if (interrupted()) std::_Exit(code);
  MPI_Finalize();
  return code;
}

// Tells every other rank to stop and waits for each to answer. What else arrives meanwhile (the
// results of a block still running when the run failed) is dropped: taking it lets a large one
// complete, so that no rank is left in a send.
void Session::say_goodbye() {
  for (int w = 1; w < size_; ++w) send(w, kQuit, "");
  const auto deadline = after(timeout_);
  for (int left = size_ - 1; left > 0;) {
    const std::optional<Message> m = receive(MPI_ANY_SOURCE, deadline);
    if (!m) {
      std::cerr << "evolve: " << left << " of the other ranks did not end within "
                << seconds_text(timeout_) << " (--rank-timeout); ending the job\n";
      faulted_ = true;
      return;
    }
    if (m->tag == kQuit) --left;
  }
}

int serve(Session& session) {
  // The first message is the run's setup, or kQuit when rank 0 has no run (--help, bad input).
  Message m = receive(0);
  if (m.tag == kQuit) {
    send(0, kQuit, "");
    return 0;
  }
  std::unique_ptr<RankEvaluator> own;
  try {
    own = build(decode_setup(m.bytes));
  } catch (const std::exception& e) {
    return fail_with(e);
  }
  ByteWriter ready;
  ready.u32(static_cast<std::uint32_t>(own->evaluator->threads()));
  ready.str(session.host());
  send(0, kReady, ready.bytes());
  while (true) {
    m = receive(0);
    if (m.tag == kQuit) break;
    try {
      const Block b = decode_block(m.bytes);
      const std::vector<EpisodeResult> results =
          own->evaluator->evaluate(b.genomes, b.generation, b.stage, b.first_index);
      send(0, kResults, encode_results(b.first_index, results));
    } catch (const InterruptedError& e) {
      send(0, kInterrupted, e.what());
      return wait_for_quit(130);
    } catch (const std::exception& e) {
      return fail_with(e);
    }
  }
  send(0, kQuit, "");
  return 0;
}

MpiEvaluatorFactory::MpiEvaluatorFactory(Session& session, std::chrono::duration<double> timeout)
    : session_(session), timeout_(timeout) {
  session_.set_timeout(timeout);
}

std::unique_ptr<Evaluator> MpiEvaluatorFactory::make(const EvaluatorInputs& inputs) {
  return std::make_unique<MpiEvaluator>(session_, inputs, timeout_);
}

}  // namespace gaitlab::mpi
