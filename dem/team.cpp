#include "dem/team.hpp"

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace augur::dem {

namespace {

void futex_wait(std::atomic<std::uint32_t>* word, std::uint32_t expected) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), FUTEX_WAIT_PRIVATE, expected, nullptr, nullptr, 0);
}
void futex_wake_all(std::atomic<std::uint32_t>* word) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}
inline void cpu_relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

}  // namespace

Team::Team(int threads) : size_(std::max(1, threads)) {
  for (int m = 1; m < size_; ++m) threads_.emplace_back([this, m] { helper(m); });
}

Team::~Team() {
  stop_.store(true);
  notify();
  for (auto& t : threads_) t.join();
}

// spin for kSpin, then sleep on the futex word until cond() holds
template <class Cond>
void Team::wait_until(Cond cond) {
  if (cond()) return;
  const auto t0 = std::chrono::steady_clock::now();
  do {
    for (int r = 0; r < 64; ++r) {
      if (cond()) return;
      cpu_relax();
    }
  } while (std::chrono::steady_clock::now() - t0 < kSpin);
  for (;;) {
    // the notifier changes the state, bumps wake_, then wakes if it sees a sleeper:
    // either it sees this one, or this one sees the bump (and so the change)
    sleepers_.fetch_add(1);
    const std::uint32_t w = wake_.load();
    if (cond()) {
      sleepers_.fetch_sub(1);
      return;
    }
    futex_wait(&wake_, w);
    sleepers_.fetch_sub(1);
    if (cond()) return;
  }
}

void Team::notify() {
  wake_.fetch_add(1);
  if (sleepers_.load() > 0) futex_wake_all(&wake_);
}

void Team::run_job(ChunkFn fn, void* ctx, std::initializer_list<int> chunks) {
  const int phases = static_cast<int>(chunks.size());
  if (size_ == 1) {  // no helpers: the chunks in order
    int p = 0;
    for (const int n : chunks) {
      for (int c = 0; c < n; ++c) fn(ctx, p, c, 0);
      ++p;
    }
    return;
  }
  Job j;
  j.fn = fn;
  j.ctx = ctx;
  j.phases = std::min(phases, kMaxPhases);
  int p = 0;
  for (const int n : chunks) {
    if (p < kMaxPhases) j.chunks[p] = std::max(1, n);
    ++p;
  }
  j.seq0 = next_seq_;
  next_seq_ += static_cast<std::uint64_t>(j.phases) + 1;  // + the closed mark after the last phase
  // open phase 0 (no member can hold a chunk: every earlier phase has closed)
  done_.store(j.seq0 << kBits);
  claim_.store(j.seq0 << kBits, std::memory_order_release);
  // publish the job
  const std::uint64_t l = job_lock_.load(std::memory_order_relaxed);
  job_lock_.store(l + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  job_fn_.store(j.fn, std::memory_order_relaxed);
  job_ctx_.store(j.ctx, std::memory_order_relaxed);
  job_phases_.store(j.phases, std::memory_order_relaxed);
  for (int q = 0; q < kMaxPhases; ++q) job_chunks_[q].store(j.chunks[q], std::memory_order_relaxed);
  job_seq0_.store(j.seq0, std::memory_order_relaxed);
  job_id_.fetch_add(1, std::memory_order_relaxed);
  job_lock_.store(l + 2, std::memory_order_release);
  notify();
  work(j, 0);
}

bool Team::read_job(Job& j, std::uint64_t& id) {
  const std::uint64_t l1 = job_lock_.load(std::memory_order_acquire);
  if (l1 & 1) return false;
  j.fn = job_fn_.load(std::memory_order_relaxed);
  j.ctx = job_ctx_.load(std::memory_order_relaxed);
  j.phases = job_phases_.load(std::memory_order_relaxed);
  for (int q = 0; q < kMaxPhases; ++q) j.chunks[q] = job_chunks_[q].load(std::memory_order_relaxed);
  j.seq0 = job_seq0_.load(std::memory_order_relaxed);
  id = job_id_.load(std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  return job_lock_.load(std::memory_order_relaxed) == l1;
}

void Team::work(const Job& j, int member) {
  for (int p = 0; p < j.phases; ++p) {
    const std::uint64_t seq = j.seq0 + static_cast<std::uint64_t>(p);
    const std::uint64_t n = static_cast<std::uint64_t>(j.chunks[p]);
    // claim chunks of phase p while it is open and has some left
    for (;;) {
      std::uint64_t s = claim_.load(std::memory_order_acquire);
      if ((s >> kBits) != seq || (s & kMask) >= n) break;
      if (!claim_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
      j.fn(j.ctx, p, static_cast<int>(s & kMask), member);
      const std::uint64_t d = done_.fetch_add(1, std::memory_order_acq_rel) + 1;
      if ((d & kMask) == n) {  // the phase's last chunk: close it, open the next (or mark the job closed)
        const std::uint64_t next = seq + 1;
        done_.store(next << kBits, std::memory_order_relaxed);
        claim_.store(p + 1 < j.phases ? next << kBits : (next << kBits) | kMask, std::memory_order_release);
        notify();
      }
    }
    // wait for the chunks others hold
    wait_until([&] { return (claim_.load(std::memory_order_acquire) >> kBits) != seq; });
  }
}

void Team::helper(int member) {
  std::uint64_t last = 0;
  for (;;) {
    wait_until([&] { return stop_.load() || job_id_.load() != last; });
    if (stop_.load()) return;
    Job j;
    std::uint64_t id = 0;
    if (!read_job(j, id)) continue;  // being posted: read again
    last = id;
    work(j, member);
  }
}

namespace {

// busy and total jiffies of each CPU in /proc/stat (index = CPU number)
bool read_cpu_times(std::vector<std::pair<double, double>>& t) {
  std::ifstream f("/proc/stat");
  if (!f) return false;
  std::string line;
  t.clear();
  while (std::getline(f, line)) {
    if (line.compare(0, 3, "cpu") != 0 || line.size() < 4 || line[3] < '0' || line[3] > '9') continue;
    std::istringstream in(line.substr(3));
    std::size_t cpu = 0;
    double user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    in >> cpu >> user >> nice >> sys >> idle >> iowait >> irq >> softirq >> steal;
    if (!in) continue;
    if (t.size() <= cpu) t.resize(cpu + 1, {0.0, 0.0});
    const double busy = user + nice + sys + irq + softirq + steal;
    t[cpu] = {busy, busy + idle + iowait};
  }
  return !t.empty();
}

}  // namespace

int free_cores(int sample_ms) {
  cpu_set_t set;
  CPU_ZERO(&set);
  int n = static_cast<int>(std::thread::hardware_concurrency());
  const bool have_set = sched_getaffinity(0, sizeof set, &set) == 0;
  if (have_set) n = CPU_COUNT(&set);
  n = std::max(1, n);
  std::vector<std::pair<double, double>> a, b;
  if (sample_ms <= 0 || !read_cpu_times(a)) return n;
  std::this_thread::sleep_for(std::chrono::milliseconds(sample_ms));
  if (!read_cpu_times(b)) return n;
  double free = 0;
  for (std::size_t c = 0; c < std::min(a.size(), b.size()); ++c) {
    if (have_set && !CPU_ISSET(c, &set)) continue;
    const double total = b[c].second - a[c].second, busy = b[c].first - a[c].first;
    free += total > 0 ? std::clamp(1.0 - busy / total, 0.0, 1.0) : 1.0;
  }
  return std::clamp(static_cast<int>(std::lround(free)), 1, n);
}

}  // namespace augur::dem
