// What the ranks of an MPI run say to each other (evolution/mpi/mpi_evaluator.h), and how:
// every message is one MPI_BYTE message of util/bytes.h's encoding, so fitness values travel
// as their bits. The exchange, rank 0 with each other rank w:
//   0 -> w  kSetup     the robot file's bytes, the backend, the resolved config and the bytes of
//                      its [episode] start_from controller
//   w -> 0  kReady     w's evaluator is built (its thread count): w asks for work
//           kFailed    w cannot go on (the error's text); it waits for kQuit
//           kInterrupted  a signal ended w's block (util/interrupt.h: "interrupted by SIGTERM");
//                      it waits for kQuit
//   0 -> w  kBlock     a block of genomes to score (generation, stage, first index, genomes)
//   w -> 0  kResults   the block's results, which also ask for the next block
//   0 -> w  kQuit      the run is over (w may be in any state but evaluating)
// A rank waiting for work has one request at rank 0, answered when there is work: between
// generations the request waits there, so no message says "no more work for now".
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evolution/episode.h"
#include "evolution/fitness.h"
#include "evolution/optimizer.h"

namespace gaitlab::mpi {

enum Tag : int { kSetup = 1, kReady, kFailed, kBlock, kResults, kQuit, kInterrupted };

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

// Makes the calling thread's sleeps as short as asked (Linux adds up to 50 us to each by
// default), for receive()'s naps: called once by the thread that polls.
void prepare_polling();
// The next message from `source` (MPI_ANY_SOURCE: anyone), or nothing once `deadline` has
// passed or `give_up()` is true. It polls (MPI_Iprobe) with sleeps rather than blocking in
// MPI_Recv, which Open MPI does by spinning a core: rank 0's own threads evaluate beside it, and
// a worker waits through rank 0's writes between generations.
std::optional<Message> receive(int source, std::chrono::steady_clock::time_point deadline,
                               const std::function<bool()>& give_up = {});
// The same without a deadline.
Message receive(int source);
// A blocking send, for small messages and to rank 0 (whose death ends the job anyway).
void send(int destination, int tag, const std::string& bytes);

struct Setup {
  std::string robot_text;
  std::string backend;
  std::string config_toml;  // to_toml of the resolved config, run keys included
  std::uint64_t robot_hash = 0;
  std::uint64_t config_hash = 0;
  std::string start_from_text;  // [episode] start_from's bytes (EpisodeConfig::start_from_text)
};
std::string encode(const Setup& setup);
Setup decode_setup(const std::string& bytes);

// A block: genomes [first_index, first_index + genomes.size()) of a generation.
struct Block {
  int generation = 0;
  Stage stage = Stage::kStand;
  int first_index = 0;
  std::vector<Genome> genomes;
};
std::string encode_block(int generation, Stage stage, int first_index,
                         std::span<const Genome> genomes);
Block decode_block(const std::string& bytes);

// A block's results: first_index, then each EpisodeResult whole (fitness bits, failed, steps,
// episodes, error text).
std::string encode_results(int first_index, std::span<const EpisodeResult> results);
struct Results {
  int first_index = 0;
  std::vector<EpisodeResult> results;
};
Results decode_results(const std::string& bytes);

}  // namespace gaitlab::mpi
