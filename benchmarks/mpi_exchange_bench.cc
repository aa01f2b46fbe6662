// mpi_exchange_bench: what one exchange of `mpirun -np N evolve` costs, measured with evolve's
// own messages and polling (evolution/mpi/wire.h). Rank 1 plays a worker: it sends a block's
// results, which ask for the next block, and waits for that block from rank 0. Reported per
// block size (genomes) and genome size (weights): the bytes each way and the round trip, back to
// back and after some work between exchanges (rank 0's polling has slowed down by then, as
// during a generation), and the CPU a rank spends polling while it waits.
//   mpirun -np 2 build/benchmarks/mpi_exchange_bench [--weights 3948] [--exchanges 2000]
// (3948: the paper's 26-74-26 network on the humanoid.) The figures go into evolution/README.md.
#include <mpi.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "evolution/mpi/wire.h"

namespace {

using gaitlab::EpisodeResult;
using gaitlab::Genome;
using gaitlab::Stage;
namespace mpi = gaitlab::mpi;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Exchange {
  int genomes;
  int weights;
  int work_us;  // rank 1's "episodes" between exchanges: 0, or up to this many microseconds
};

// Rank 0: answers each request with a block, as MpiEvaluator::hand_out does.
void serve_blocks(const Exchange& shape, int exchanges) {
  const std::vector<Genome> block(static_cast<std::size_t>(shape.genomes),
                                  Genome(static_cast<std::size_t>(shape.weights), 0.25));
  for (int i = 0; i < exchanges; ++i) {
    const mpi::Message request = mpi::receive(MPI_ANY_SOURCE);
    mpi::send(request.source, mpi::kBlock, mpi::encode_block(i, Stage::kWalk, 0, block));
  }
}

// Rank 1: the round trip of each exchange, in microseconds; prints the row.
void ask_for_blocks(const Exchange& shape, int exchanges) {
  const std::vector<EpisodeResult> results(static_cast<std::size_t>(shape.genomes));
  const std::string request = mpi::encode_results(0, results);
  std::mt19937 random(1);
  std::uniform_int_distribution<int> work(0, shape.work_us);
  std::vector<double> round_trips;
  std::size_t block_bytes = 0;
  for (int i = 0; i < exchanges; ++i) {
    if (shape.work_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(work(random)));
    const auto start = Clock::now();
    mpi::send(0, mpi::kResults, request);
    block_bytes = mpi::receive(0).bytes.size();
    round_trips.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  std::sort(round_trips.begin(), round_trips.end());
  std::printf("%7d %8d %9zu %10zu %8s %9.1f %9.1f %9.1f\n", shape.genomes, shape.weights,
              request.size(), block_bytes, shape.work_us > 0 ? "0-5 ms" : "none",
              round_trips.front(), median(round_trips), round_trips[round_trips.size() * 9 / 10]);
}

// The CPU a waiting rank spends polling: rank 1 waits `seconds` for a message rank 0 sends late.
void idle_cost(int rank, double seconds) {
  if (rank == 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    mpi::send(1, mpi::kQuit, "");
    return;
  }
  const double cpu = cpu_seconds();
  const auto start = Clock::now();
  mpi::receive(0);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("a waiting rank's polling: %.2f%% of a core (%.3f s CPU in %.2f s)\n",
              100.0 * (cpu_seconds() - cpu) / wall, cpu_seconds() - cpu, wall);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  mpi::prepare_polling();  // as evolve's ranks do
  CLI::App app("Times one exchange of mpirun evolve (a block's results in, the next block out)",
               "mpi_exchange_bench");
  int weights = 3948, exchanges = 2000;
  app.add_option("--weights", weights, "Weights per genome (3948: the paper's network)");
  app.add_option("--exchanges", exchanges, "Exchanges per row");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (rank == 0) app.exit(e);
    MPI_Finalize();
    return 2;
  }
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "mpi_exchange_bench: run it with mpirun -np 2\n");
    MPI_Finalize();
    return 2;
  }
  char host[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(host, &length);
  if (rank == 1) {
    std::printf("round trip of one exchange, rank 1 -> 0 -> 1 on %s, %d exchanges a row (us)\n",
                host, exchanges);
    std::printf("%7s %8s %9s %10s %8s %9s %9s %9s\n", "genomes", "weights", "results_B", "block_B",
                "work", "min", "median", "p90");
  }
  for (const Exchange shape :
       {Exchange{1, weights, 0}, Exchange{2, weights, 0}, Exchange{1, weights, 5000},
        Exchange{2, weights, 5000}, Exchange{1, 450, 0}, Exchange{1, 450, 5000}}) {
    const int n = shape.work_us > 0 ? exchanges / 4 : exchanges;
    if (rank == 0) {
      serve_blocks(shape, n);
    } else {
      ask_for_blocks(shape, n);
    }
    std::fflush(stdout);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  idle_cost(rank, 3.0);
  MPI_Finalize();
  return 0;
}
