// A fixed set of worker threads (std::jthread) that run one indexed job at a time:
// parallel_for(n, f) calls f(worker, i) once for every i in [0, n), each on some worker, and
// returns when all are done. `worker` (0..size()-1) lets the caller give every thread its own
// engine objects, so no engine state is ever shared between threads. Which worker gets which
// index varies from run to run; callers make results depend on i only.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitlab {

class ThreadPool {
 public:
  // `threads` workers; 0 means std::thread::hardware_concurrency() (at least 1).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()); }

  // Runs job(worker, i) for i in [0, n). If a job throws, the remaining indices are skipped
  // and the first exception is rethrown here.
  void parallel_for(int n, const std::function<void(int worker, int index)>& job);

 private:
  void work(std::stop_token stop, int worker);

  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;    // indices in the current batch
  int next_ = 0;     // next index to hand out
  int running_ = 0;  // jobs in progress
  std::exception_ptr error_;
  std::vector<std::jthread> workers_;
};

// The most workers a `threads` setting may ask for (--threads, an evolution config's threads):
// a fixed cap rather than a multiple of this machine's cores, so that a config valid on one
// machine is valid on every one. Evaluation is parallel over a generation's genomes, and the
// largest pools in evolution/configs are a few hundred: more threads than that would only
// wait, and a million of them fail to start ("Resource temporarily unavailable").
inline constexpr int kMaxThreads = 256;

// The number of workers a `threads` setting means (0 = all cores).
int resolve_threads(int threads);

}  // namespace gaitlab
