#include "footfollow/platform/logger_thread.hpp"

#include <cerrno>
#include <chrono>

#include "footfollow/platform/rt_thread.hpp"

namespace ff::platform {

Status LoggerThread::start(LogRing& ring, const char* path, int poll_ms) {
  if (thread_.joinable()) return fail(Fault::kBadArgument);
  file_ = std::fopen(path, "w");
  if (file_ == nullptr) {
    errno_.store(errno, std::memory_order_relaxed);
    failed_.store(true, std::memory_order_release);
    return fail(Fault::kIo);
  }
  ring_ = &ring;
  poll_ms_ = poll_ms > 0 ? poll_ms : 10;
  quit_ = false;
  failed_ = false;
  errno_ = 0;
  written_ = 0;
  writeCsvHeader(file_);
  check(std::fflush(file_));
  if (failed()) {  // e.g. /dev/full: refuse before anything drives
    std::fclose(file_);
    file_ = nullptr;
    return fail(Fault::kIo);
  }
  thread_ = std::thread([this] {
    nameCurrentThread("ff-log");
    while (!quit_.load(std::memory_order_acquire)) {
      drain();
      if (!failed()) check(std::fflush(file_));
      std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms_));
    }
  });
  return {};
}

void LoggerThread::check(int rc) noexcept {
  if (failed()) return;
  if (rc == 0 && std::ferror(file_) == 0) return;
  errno_.store(errno != 0 ? errno : EIO, std::memory_order_relaxed);
  failed_.store(true, std::memory_order_release);
}

// After a write error the records are popped and discarded (the ring never fills on our account).
void LoggerThread::drain() noexcept {
  LogRecord r;
  while (ring_->pop(r)) {
    if (failed()) continue;
    errno = 0;
    writeCsvRow(file_, r);
    check(0);
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void LoggerThread::stop() noexcept {
  if (!thread_.joinable()) return;
  quit_.store(true, std::memory_order_release);
  thread_.join();
  drain();
  if (!failed()) {
    std::fprintf(file_, "# pushed=%llu dropped=%llu\n", static_cast<unsigned long long>(ring_->pushed()),
                 static_cast<unsigned long long>(ring_->dropped()));
    check(std::fflush(file_));
  }
  const int rc = std::fclose(file_);
  if (rc != 0 && !failed()) {
    errno_.store(errno, std::memory_order_relaxed);
    failed_.store(true, std::memory_order_release);
  }
  file_ = nullptr;
}

}  // namespace ff::platform
