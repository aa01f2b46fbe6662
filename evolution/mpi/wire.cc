#include "evolution/mpi/wire.h"

#include <mpi.h>

#include <algorithm>
#include <thread>

#include "util/bytes.h"

namespace gaitlab::mpi {

namespace {

using Clock = std::chrono::steady_clock;

// Polling: a message is seen within 20 us of its arrival while a rank has waited briefly, and
// within 250 us at worst (about 4000 looks a second: under 1% of a core, measured by
// benchmarks/mpi_exchange_bench.cc with the exchange latency it gives).
constexpr auto kFirstNap = std::chrono::microseconds(20);
constexpr auto kLongestNap = std::chrono::microseconds(250);

Message take(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

}  // namespace

std::optional<Message> receive(int source, Clock::time_point deadline) {
  auto nap = std::chrono::duration_cast<Clock::duration>(kFirstNap);
  while (true) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) return take(status);
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(nap);
    nap = std::min<Clock::duration>(nap * 2, kLongestNap);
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
