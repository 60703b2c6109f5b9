// No heap allocation after open(): 10,000 send()+poll() iterations of ArcosLink over a pty to
// the fake Pioneer, plus stopNow/enable, count zero allocations on the calling thread. Link and
// fake run in lock-step on one SimClock (arcos_lockstep.hpp), so the fake is serviced on the
// counted thread too, and no poll can fail because the host is slow. malloc/calloc/realloc and operator new are interposed with
// a per-thread counter for this executable (test_hal_system); the first test proves it counts.
// NOTE: only one such interposer may exist per test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "arcos_lockstep.hpp"
#include "footfollow/hal/linux/arcos_link.hpp"
#include "footfollow/hal/linux/serial_port.hpp"
#include "footfollow/hal/sim/fake_pioneer.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FF_ARCOS_NO_INTERPOSE 1
#endif

namespace {
std::atomic<long> g_arcos_allocs{0};
__attribute__((tls_model("initial-exec"))) thread_local bool t_arcos_counting = false;
inline void noteAlloc() noexcept {
  if (t_arcos_counting) g_arcos_allocs.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifndef FF_ARCOS_NO_INTERPOSE
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) { noteAlloc(); return __libc_malloc(n); }
void* calloc(std::size_t a, std::size_t b) { noteAlloc(); return __libc_calloc(a, b); }
void* realloc(void* p, std::size_t n) { noteAlloc(); return __libc_realloc(p, n); }
void free(void* p) { __libc_free(p); }
}
namespace {
void* allocOrThrow(std::size_t n) {
  noteAlloc();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* allocAligned(std::size_t n, std::align_val_t a) {
  noteAlloc();
  void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace
void* operator new(std::size_t n) { return allocOrThrow(n); }
void* operator new[](std::size_t n) { return allocOrThrow(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { noteAlloc(); return __libc_malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { noteAlloc(); return __libc_malloc(n == 0 ? 1 : n); }
void* operator new(std::size_t n, std::align_val_t a) { return allocAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocAligned(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

namespace ff::hal {
namespace {

struct Counting {
  Counting() : start(g_arcos_allocs.load()) { t_arcos_counting = true; }
  ~Counting() { t_arcos_counting = false; }
  long count() const { return g_arcos_allocs.load() - start; }
  long start;
};

TEST(ArcosZeroAlloc, CounterCounts) {
#ifdef FF_ARCOS_NO_INTERPOSE
  GTEST_SKIP() << "interposition disabled under AddressSanitizer";
#endif
  long n = 0;
  {
    Counting c;
    std::vector<int> v(8);
    void* m = std::malloc(4);
    std::free(m);
    n = c.count();
    ASSERT_EQ(v.size(), 8u);
  }
  EXPECT_GE(n, 2);
}

TEST(ArcosZeroAlloc, TenThousandSendPollIterationsAfterOpen) {
#ifdef FF_ARCOS_NO_INTERPOSE
  GTEST_SKIP() << "interposition disabled under AddressSanitizer";
#endif
  test::ArcosSimRig rig(test::Wire::kPty);
  ArcosLink& link = rig.link();
  ASSERT_TRUE(link.open());
  long n = 0;
  std::uint32_t packets = 0;
  int ok_polls = 0;
  {
    Counting c;
    (void)link.enableMotors(true);
    for (int i = 0; i < 10'000; ++i) {
      (void)link.send({0.001f * static_cast<float>(i % 300), 0.002f * static_cast<float>(i % 50)});
      if (auto s = link.poll()) {
        packets = s->packets;
        ++ok_polls;
      }
      if (i % 2000 == 1999) link.stopNow();
      rig.advance(1);  // 1 ms of simulated time per iteration: 10 s, 100 SIPs
    }
    (void)link.enableMotors(false);
    n = c.count();
  }
  std::printf("10000 send+poll iterations: %ld heap allocations, %d good polls, %u SIPs\n", n, ok_polls, packets);
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ok_polls, 10'000);
  EXPECT_GE(packets, 95u);
  link.close();
}

}  // namespace
}  // namespace ff::hal
