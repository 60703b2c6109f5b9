#include "footfollow/platform/logger_thread.hpp"

#include <chrono>

#include "footfollow/platform/rt_thread.hpp"

namespace ff::platform {

Status LoggerThread::start(LogRing& ring, const char* path, int poll_ms) {
  if (thread_.joinable()) return fail(Fault::kBadArgument);
  file_ = std::fopen(path, "w");
  if (file_ == nullptr) return fail(Fault::kIo);
  ring_ = &ring;
  poll_ms_ = poll_ms > 0 ? poll_ms : 10;
  quit_ = false;
  writeCsvHeader(file_);
  thread_ = std::thread([this] {
    nameCurrentThread("ff-log");
    while (!quit_.load(std::memory_order_acquire)) {
      drain();
      std::fflush(file_);
      std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms_));
    }
  });
  return {};
}

void LoggerThread::drain() noexcept {
  LogRecord r;
  while (ring_->pop(r)) {
    writeCsvRow(file_, r);
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void LoggerThread::stop() noexcept {
  if (!thread_.joinable()) return;
  quit_.store(true, std::memory_order_release);
  thread_.join();
  drain();
  std::fprintf(file_, "# pushed=%llu dropped=%llu\n", static_cast<unsigned long long>(ring_->pushed()),
               static_cast<unsigned long long>(ring_->dropped()));
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace ff::platform
