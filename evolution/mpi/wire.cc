#include "evolution/mpi/wire.h"

#include <mpi.h>
#include <sys/prctl.h>

#include <algorithm>
#include <thread>

#include "util/bytes.h"

namespace gaitlab::mpi {

namespace {

using Clock = std::chrono::steady_clock;

// How a waiting rank polls (MPI_Iprobe): without sleeping for its first 50 us (a worker's next
// block comes that soon, when rank 0 is ready), then with naps growing from 20 us to 200 us,
// and after 20 ms of waiting (between generations) every 1 ms. Measured with
// benchmarks/mpi_exchange_bench.cc: the round trips and the idle cost in evolution/README.md.
constexpr auto kSpin = std::chrono::microseconds(50);
constexpr auto kFirstNap = std::chrono::microseconds(20);
constexpr auto kLongestNap = std::chrono::microseconds(200);
constexpr auto kIdle = std::chrono::milliseconds(20);
constexpr auto kIdleNap = std::chrono::milliseconds(1);

Message take(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

}  // namespace

void prepare_polling() {
  ::prctl(PR_SET_TIMERSLACK, 1000UL);  // 1 us
}

std::optional<Message> receive(int source, Clock::time_point deadline,
                               const std::function<bool()>& give_up) {
  const auto start = Clock::now();
  Clock::duration nap = kFirstNap;
  while (true) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) return take(status);
    const auto now = Clock::now();
    if (now >= deadline || (give_up && give_up())) return std::nullopt;
    if (now - start < kSpin) {
      std::this_thread::yield();
    } else if (now - start < kIdle) {
      std::this_thread::sleep_for(nap);
      nap = std::min<Clock::duration>(nap * 2, kLongestNap);
    } else {
      std::this_thread::sleep_for(kIdleNap);
    }
  }
}

Message receive(int source) {
  return *receive(source, Clock::time_point::max());
}

void send(int destination, int tag, const std::string& bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag,
           MPI_COMM_WORLD);
}

std::string encode(const Setup& setup) {
  ByteWriter w;
  w.str(setup.robot_text);
  w.str(setup.backend);
  w.str(setup.config_toml);
  w.u64(setup.robot_hash);
  w.u64(setup.config_hash);
  w.str(setup.start_from_text);
  return w.take();
}

Setup decode_setup(const std::string& bytes) {
  ByteReader r(bytes);
  Setup s;
  s.robot_text = r.str();
  s.backend = r.str();
  s.config_toml = r.str();
  s.robot_hash = r.u64();
  s.config_hash = r.u64();
  s.start_from_text = r.str();
  return s;
}

std::string encode_block(int generation, Stage stage, int first_index,
                         std::span<const Genome> genomes) {
  ByteWriter w;
  w.i64(generation);
  w.u32(static_cast<std::uint32_t>(stage));
  w.i64(first_index);
  w.u64(genomes.size());
  for (const Genome& g : genomes) w.f64s(g);
  return w.take();
}

Block decode_block(const std::string& bytes) {
  ByteReader r(bytes);
  Block b;
  b.generation = static_cast<int>(r.i64());
  b.stage = static_cast<Stage>(r.u32());
  b.first_index = static_cast<int>(r.i64());
  b.genomes.resize(r.u64());
  for (Genome& g : b.genomes) g = r.f64s();
  return b;
}

std::string encode_results(int first_index, std::span<const EpisodeResult> results) {
  ByteWriter w;
  w.i64(first_index);
  w.u64(results.size());
  for (const EpisodeResult& e : results) {
    w.f64(e.fitness);
    w.u32(e.failed ? 1 : 0);
    w.i64(e.steps);
    w.i64(e.episodes);
    w.str(e.error);
  }
  return w.take();
}

Results decode_results(const std::string& bytes) {
  ByteReader r(bytes);
  Results out;
  out.first_index = static_cast<int>(r.i64());
  out.results.resize(r.u64());
  for (EpisodeResult& e : out.results) {
    e.fitness = r.f64();
    e.failed = r.u32() != 0;
    e.steps = static_cast<int>(r.i64());
    e.episodes = static_cast<int>(r.i64());
    e.error = r.str();
  }
  return out;
}

}  // namespace gaitlab::mpi
