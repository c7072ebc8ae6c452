// tests/common/alloc_counter.h — counts heap allocations (malloc, calloc, realloc,
// posix_memalign, aligned_alloc, operator new) made by the calling thread or any thread while a
// counter is active, to prove that hot paths do not allocate.
#pragma once

#include <cstddef>

namespace stickbot::test {

class AllocCounter {
 public:
  AllocCounter();   // starts counting
  ~AllocCounter();  // stops
  size_t count() const;
  // False under AddressSanitizer (it owns malloc): tests that count must skip then.
  static bool available();
};

}  // namespace stickbot::test
