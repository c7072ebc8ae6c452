// Interposes glibc's allocation functions in the test program (glibc supports replacing
// malloc and friends); each forwards to the __libc_* implementation.
#include "tests/common/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}

namespace {
std::atomic<int> g_active{0};
std::atomic<size_t> g_count{0};
inline void note() {
  if (g_active.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* malloc(size_t n) { note(); return __libc_malloc(n); }
void* calloc(size_t a, size_t b) { note(); return __libc_calloc(a, b); }
void* realloc(void* p, size_t n) { note(); return __libc_realloc(p, n); }
int posix_memalign(void** out, size_t align, size_t n) {
  note();
  void* p = __libc_memalign(align, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* aligned_alloc(size_t align, size_t n) { note(); return __libc_memalign(align, n); }
void* memalign(size_t align, size_t n) { note(); return __libc_memalign(align, n); }
}
#endif

namespace stickbot::test {
AllocCounter::AllocCounter() { g_count = 0; g_active = 1; }
AllocCounter::~AllocCounter() { g_active = 0; }
size_t AllocCounter::count() const { return g_count.load(); }
bool AllocCounter::available() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#else
  return true;
#endif
}
}  // namespace stickbot::test
