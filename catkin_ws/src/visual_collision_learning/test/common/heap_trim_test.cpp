#include "visual_collision_learning/common/heap_trim.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <thread>
#include <vector>

namespace vcl = visual_collision_learning;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // ASan's own allocator keeps freed memory in quarantine
#else
constexpr bool kSanitized = false;
#endif

// What the manager's worker threads do: many blocks below the mmap threshold, written, freed, except one kept last
// (so that the arena's top cannot shrink and only a trim of the middle gives the pages back).
std::unique_ptr<char[]> churn(std::size_t blocks, std::size_t block_bytes) {
  std::vector<std::unique_ptr<char[]>> held;
  for (std::size_t i = 0; i < blocks; ++i) {
    held.emplace_back(new char[block_bytes]);
    std::memset(held.back().get(), 1, block_bytes);
  }
  std::unique_ptr<char[]> pin(new char[block_bytes]);
  std::memset(pin.get(), 1, block_bytes);
  return pin;
}

}  // namespace

TEST(HeapTrim, ResidentBytesIsThisProcesssMemory) {
  const std::size_t before = vcl::residentBytes();
  ASSERT_GT(before, 0u);
  std::vector<char> touched(64u << 20, 1);  // 64 MiB, written
  EXPECT_GE(vcl::residentBytes(), before + (48u << 20));
  EXPECT_EQ(touched[touched.size() / 2], 1);  // used, so that the allocation cannot be elided
}

TEST(HeapTrim, FreedArenaMemoryGoesBackToTheSystem) {
  if (kSanitized) GTEST_SKIP() << "AddressSanitizer's allocator is not glibc's";
#if !defined(__GLIBC__)
  GTEST_SKIP() << "no glibc malloc_trim here";
#endif
  std::unique_ptr<char[]> pin;
  std::thread worker([&pin] { pin = churn(2048, 64u << 10); });  // 128 MiB in a thread's own arena
  worker.join();
  const std::size_t kept = vcl::residentBytes();
  EXPECT_TRUE(vcl::releaseFreeHeap());
  const std::size_t trimmed = vcl::residentBytes();
  EXPECT_LT(trimmed + (96u << 20), kept) << "resident " << kept << " -> " << trimmed << " bytes";
}
