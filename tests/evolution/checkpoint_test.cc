// Checkpoints: bit-exact round trip, clear messages for damaged files; the thread pool.
#include "evolution/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>

#include "evolution/simple_evolution.h"
#include "tests/support/expect_error.h"
#include "util/thread_pool.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

Checkpoint sample() {
  SimpleEvolutionParams p;
  SimpleEvolution evo(p, 40, 77);
  std::vector<double> f(60);
  for (int i = 0; i < 60; ++i) f[i] = std::sin(i * 1.7);
  f[3] = -std::numeric_limits<double>::infinity();
  evo.tell(f);
  Checkpoint c;
  c.config_hash = 0x0123456789ABCDEFULL;
  c.robot_name = "humanoid";
  c.robot_hash = 42;
  c.backend = "box2d";
  c.seed = 77;
  c.next_generation = 1;
  c.evaluations = 61;
  c.failures = 1;
  c.wall_s = 0.1 + 0.2;
  c.optimizer = "simple";
  ByteWriter w;
  evo.save_state(w);
  c.optimizer_state = w.take();
  return c;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gaitlab_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string message_of(std::string_view bytes) {
  try {
    decode_checkpoint(bytes, "run/checkpoint.bin");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Checkpoint, RoundTripIsBitExact) {
  const Checkpoint c = sample();
  const fs::path dir = temp_dir("roundtrip");
  write_checkpoint(dir / "checkpoint.bin", c);
  const Checkpoint d = read_checkpoint(dir / "checkpoint.bin");
  EXPECT_EQ(d.config_hash, c.config_hash);
  EXPECT_EQ(d.robot_name, c.robot_name);
  EXPECT_EQ(d.robot_hash, c.robot_hash);
  EXPECT_EQ(d.backend, c.backend);
  EXPECT_EQ(d.seed, c.seed);
  EXPECT_EQ(d.next_generation, c.next_generation);
  EXPECT_EQ(d.evaluations, c.evaluations);
  EXPECT_EQ(d.failures, c.failures);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(d.wall_s), std::bit_cast<std::uint64_t>(c.wall_s));
  EXPECT_EQ(d.optimizer, c.optimizer);
  EXPECT_EQ(d.optimizer_state, c.optimizer_state);
  // And the genomes in it restore bit-exactly into an optimizer.
  SimpleEvolution a(SimpleEvolutionParams{}, 40, 77), b(SimpleEvolutionParams{}, 40, 77);
  ByteReader ra(c.optimizer_state), rb(d.optimizer_state);
  a.load_state(ra);
  b.load_state(rb);
  EXPECT_EQ(a.ask(), b.ask());
  EXPECT_EQ(a.best(), b.best());
  EXPECT_EQ(encode_checkpoint(d), encode_checkpoint(c));
  // No temporary left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(Checkpoint, DamageGivesAClearMessage) {
  const std::string good = encode_checkpoint(sample());
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_EQ(message_of(flipped),
            "run/checkpoint.bin: checksum mismatch: the checkpoint is corrupt");
  EXPECT_EQ(message_of("hello, world, this is not it"),
            "run/checkpoint.bin: not a gaitlab checkpoint (bad magic)");
  EXPECT_EQ(message_of(""), "run/checkpoint.bin: not a gaitlab checkpoint (bad magic)");
  const std::string cut = good.substr(0, good.size() - 100);
  EXPECT_NE(message_of(cut).find("run/checkpoint.bin: truncated"), std::string::npos)
      << message_of(cut);
  std::string version = good;
  version[8] = 9;
  EXPECT_NE(message_of(version).find("version 9 is not supported"), std::string::npos);
}

TEST(Checkpoint, UnreadableFileNamesThePath) {
  try {
    read_checkpoint("/nonexistent/checkpoint.bin");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/checkpoint.bin: cannot read the checkpoint: cannot open (No such file "
              "or directory)");
  }
  // A device is refused unread (util/read_file.h), not read until memory runs out.
  try {
    read_checkpoint("/dev/zero");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero: cannot read the checkpoint: is not a regular file (a device, a FIFO or "
              "a socket)");
  }
}

TEST(ThreadPool, RunsEveryIndexOnceOnOwnWorkers) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    std::vector<std::atomic<int>> hits(1000);
    std::vector<std::atomic<int>> per_worker(threads);
    for (int round = 0; round < 3; ++round) {
      pool.parallel_for(1000, [&](int worker, int i) {
        ASSERT_GE(worker, 0);
        ASSERT_LT(worker, threads);
        ++hits[i];
        ++per_worker[worker];
      });
    }
    for (const auto& h : hits) EXPECT_EQ(h.load(), 3);
  }
}

TEST(ThreadPool, RethrowsTheFirstError) {
  ThreadPool pool(2);
  EXPECT_THROW_MESSAGE(pool.parallel_for(100,
                                         [](int, int i) {
                                           if (i == 17) throw std::runtime_error("job 17 failed");
                                         }),
                       std::runtime_error, "job 17 failed");
  // Still usable afterwards.
  std::atomic<int> n{0};
  pool.parallel_for(10, [&](int, int) { ++n; });
  EXPECT_EQ(n.load(), 10);
}

}  // namespace
}  // namespace gaitlab
