// LoggerThread write errors: a file that takes no byte fails start() (before anything drives);
// a later error sets failed() with its errno and the thread keeps draining without writing.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "footfollow/platform/log_ring.hpp"
#include "footfollow/platform/logger_thread.hpp"

namespace ff::platform {
namespace {

using namespace std::chrono_literals;

TEST(LoggerThreadErrors, DevFullFailsStartWithEnospc) {
  auto ring = std::make_unique<LogRing>();
  LoggerThread lt;
  auto s = lt.start(*ring, "/dev/full");
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Fault::kIo);
  EXPECT_TRUE(lt.failed());
  EXPECT_EQ(lt.errorNumber(), ENOSPC);
}

TEST(LoggerThreadErrors, AGoodFileHasNoError) {
  auto ring = std::make_unique<LogRing>();
  const std::string p = ::testing::TempDir() + "ff_logger_ok_" + std::to_string(::getpid()) + ".csv";
  LoggerThread lt;
  ASSERT_TRUE(lt.start(*ring, p.c_str(), 1).has_value());
  LogRecord r;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(ring->push(r));
  lt.stop();
  EXPECT_FALSE(lt.failed());
  EXPECT_EQ(lt.written(), 100u);
  ::unlink(p.c_str());
}

// A pipe whose reader is gone: the header fits in the pipe at start(), the rows then fail with
// EPIPE (SIGPIPE ignored for the test, restored after).
TEST(LoggerThreadErrors, LaterWriteErrorIsReportedAndDrainingGoesOn) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &old), 0);
  auto ring = std::make_unique<LogRing>();
  LoggerThread lt;
  const std::string path = "/proc/self/fd/" + std::to_string(fds[1]);
  ASSERT_TRUE(lt.start(*ring, path.c_str(), 1).has_value());
  ::close(fds[1]);  // the logger has its own descriptor
  EXPECT_FALSE(lt.failed());
  ::close(fds[0]);
  LogRecord r;
  const auto end = std::chrono::steady_clock::now() + 10s;  // generous: a CPU hog may delay the thread
  while (!lt.failed() && std::chrono::steady_clock::now() < end) {
    (void)ring->push(r);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(lt.failed());
  EXPECT_EQ(lt.errorNumber(), EPIPE);
  const std::uint64_t written = lt.written();
  for (int i = 0; i < 50; ++i) (void)ring->push(r);
  lt.stop();  // drains the rest without writing
  EXPECT_EQ(lt.written(), written);
  EXPECT_EQ(ring->dropped(), 0u);
  EXPECT_EQ(::sigaction(SIGPIPE, &old, nullptr), 0);
}

}  // namespace
}  // namespace ff::platform
