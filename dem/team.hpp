// A persistent team of threads for the parallel phases of a step.
//
// A job is a short sequence of phases; each phase is split into chunks whose
// number and bounds the caller fixes from the nominal thread count and the
// state, never from which thread runs them.  Every member claims the next
// chunk of the open phase (one atomic counter), and a phase closes when its
// last chunk is done -- not when every member has arrived.  So
//   - results depend on the chunks only: bitwise identical for a thread count
//     however the threads are scheduled;
//   - a member that lost its core to another process holds up at most the
//     one chunk it has claimed, and one that has not woken up holds up
//     nothing: the others, the caller included, run the chunks;
//   - waiting spins for a short while (kSpin), then sleeps on a futex and
//     gives the core back, so that the OS can move a preempted member onto it.
// The caller is member 0 and runs the job too; run() returns when the last
// phase has closed.  A member that comes late finds the phase sequence number
// moved on and goes back to waiting without touching the job's data.
// No OpenMP: its fork-join per region, and its spinning workers, collapse when
// a core is shared (two threads slower than one).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <thread>
#include <vector>

namespace augur::dem {

class Team {
 public:
  static constexpr int kMaxPhases = 4;
  static constexpr std::chrono::microseconds kSpin{50};  // spin this long before sleeping

  // threads - 1 helper threads, started now
  explicit Team(int threads = 1);
  ~Team();
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  int size() const { return size_; }

  // Runs f(phase, chunk, member) for every chunk of every phase, phase by
  // phase; chunks[p] >= 1 chunks in phase p.  f must not throw.
  template <class F>
  void run(F& f, std::initializer_list<int> chunks) {
    run_job(&call<F>, &f, chunks);
  }

 private:
  using ChunkFn = void (*)(void* ctx, int phase, int chunk, int member);
  template <class F>
  static void call(void* ctx, int phase, int chunk, int member) {
    (*static_cast<F*>(ctx))(phase, chunk, member);
  }
  struct Job {
    ChunkFn fn = nullptr;
    void* ctx = nullptr;
    int phases = 0;
    int chunks[kMaxPhases] = {};
    std::uint64_t seq0 = 0;  // sequence number of phase 0
  };

  void run_job(ChunkFn fn, void* ctx, std::initializer_list<int> chunks);
  void work(const Job& j, int member);
  void helper(int member);
  bool read_job(Job& j, std::uint64_t& id);
  void notify();
  template <class Cond>
  void wait_until(Cond cond);

  int size_ = 1;
  std::vector<std::thread> threads_;
  // claim_: (phase sequence number << kBits) | next chunk; done_: (sequence << kBits) | chunks done
  static constexpr int kBits = 24;
  static constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;
  alignas(64) std::atomic<std::uint64_t> claim_{0};
  alignas(64) std::atomic<std::uint64_t> done_{0};
  alignas(64) std::atomic<std::uint32_t> wake_{0};   // futex word: bumped at every change waiters wait for
  std::atomic<int> sleepers_{0};
  // the posted job, under a sequence lock (odd while written)
  alignas(64) std::atomic<std::uint64_t> job_lock_{0};
  std::atomic<std::uint64_t> job_id_{0};
  std::atomic<ChunkFn> job_fn_{nullptr};
  std::atomic<void*> job_ctx_{nullptr};
  std::atomic<int> job_phases_{0};
  std::atomic<int> job_chunks_[kMaxPhases] = {};
  std::atomic<std::uint64_t> job_seq0_{0};
  std::uint64_t next_seq_ = 1;
  std::atomic<bool> stop_{false};
};

// Cores of this process's CPU set not busy with other work: the CPU set
// (sched_getaffinity) less the share other processes used over a short
// sample of /proc/stat (sample_ms); at least 1.  The default thread count.
int free_cores(int sample_ms = 100);

}  // namespace augur::dem
