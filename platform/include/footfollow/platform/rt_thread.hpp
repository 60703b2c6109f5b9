#pragma once
// Real-time thread set-up: SCHED_FIFO at a configurable priority, mlockall(MCL_CURRENT|MCL_FUTURE),
// a prefaulted stack and CPU affinity. Each step that the system refuses (no CAP_SYS_NICE, an
// RLIMIT_MEMLOCK too small, a CPU that does not exist) falls back (SCHED_OTHER, unlocked memory,
// any CPU) and is reported in RtReport: the caller prints the warning, or refuses to run when
// real time is required. Thread: makeCurrentThreadRealtime() acts on the calling thread;
// RtThread starts a new one. Init-time only (allocates). The defaults are the control tick's.
#include <cstddef>
#include <functional>
#include <pthread.h>

namespace ff::platform {

struct RtSettings {
  bool fifo = true;                        // request SCHED_FIFO
  int priority = 80;                       // 1..99
  int cpu = -1;                            // pin to this CPU; -1 = no affinity
  bool lock_memory = true;                 // mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes = 256 * 1024;
  std::size_t stack_bytes = 1024 * 1024;   // RtThread's stack (must exceed the prefault)
  const char* name = "ff-control";         // thread name (ps, top, /proc/<pid>/task/*/comm);
                                           // at most 15 characters; nullptr keeps the inherited one
};

struct RtReport {
  bool fifo = false;             // SCHED_FIFO is in effect
  int priority = 0;              // effective priority (0 under SCHED_OTHER)
  bool memory_locked = false;
  bool affinity = false;         // pinned as asked (true too when no pinning was asked)
  bool stack_prefaulted = false;
  char warning[320] = {};        // empty when everything asked for was granted
  [[nodiscard]] bool complete() const noexcept { return warning[0] == '\0'; }
};

// Names the calling thread (cut to 15 characters). Best effort: a refusal is ignored.
void nameCurrentThread(const char* name) noexcept;

// Applies the settings to the calling thread (mlockall is process-wide).
[[nodiscard]] RtReport makeCurrentThreadRealtime(const RtSettings& s) noexcept;

class RtThread {
 public:
  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread() { join(); }
  // Starts body on a new thread that first applies the settings. Returns false if the thread
  // could not be created. report() is valid once started() is true.
  bool start(const RtSettings& s, std::function<void()> body);
  void join() noexcept;
  [[nodiscard]] bool running() const noexcept { return joinable_; }
  // Blocks until the new thread has applied its settings, then returns what it got.
  [[nodiscard]] RtReport report();

 private:
  static void* trampoline(void* self);
  pthread_t thread_{};
  bool joinable_ = false;
  RtSettings settings_;
  std::function<void()> body_;
  RtReport report_;
  pthread_mutex_t mutex_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t cond_ = PTHREAD_COND_INITIALIZER;
  bool ready_ = false;
};

}  // namespace ff::platform
