#pragma once
// The logger thread ("ff-log"): drains a LogRing into a CSV file (non-RT, normal priority). It
// polls every poll_ms when the ring is empty; stop() drains what is left, writes a final
// "# dropped=N" line and closes the file. Thread: start/stop from the owning (main) thread;
// failed()/errorNumber() from any thread.
// Write errors: start() writes and flushes the CSV header, so a file that cannot take a byte
// (/dev/full, a full disk) fails start() (Fault::kIo) before the motors are enabled. A later
// error (fwrite/fflush/fclose failing, e.g. ENOSPC) sets failed() and errorNumber() once; the
// thread then keeps draining the ring without writing. The program warns and keeps driving
// (docs/platform.md, "Log write errors").
#include <atomic>
#include <cstdio>
#include <thread>

#include "footfollow/core/result.hpp"
#include "footfollow/platform/log_ring.hpp"

namespace ff::platform {

class LoggerThread {
 public:
  LoggerThread() = default;
  LoggerThread(const LoggerThread&) = delete;
  LoggerThread& operator=(const LoggerThread&) = delete;
  ~LoggerThread() { stop(); }

  // Opens path for writing (Fault::kIo if it cannot) and starts draining.
  [[nodiscard]] Status start(LogRing& ring, const char* path, int poll_ms = 10);
  void stop() noexcept;
  [[nodiscard]] std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  // True after the first write error; errorNumber() is its errno (valid once failed()).
  [[nodiscard]] bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  [[nodiscard]] int errorNumber() const noexcept { return errno_.load(std::memory_order_relaxed); }

 private:
  void drain() noexcept;
  void check(int rc) noexcept;  // records the first write error
  LogRing* ring_ = nullptr;
  std::FILE* file_ = nullptr;
  int poll_ms_ = 10;
  std::atomic<bool> quit_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> failed_{false};
  std::atomic<int> errno_{0};
  std::thread thread_;
};

}  // namespace ff::platform
