#include "app/heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace nullspace {
namespace {

// Blocks below this come from the heap (above it, from their own mapping,
// returned to the system when freed).
constexpr size_t kMmapThreshold = size_t{256} << 20;
// The heap is not given back to the system below this size.
constexpr size_t kTrimThreshold = size_t{1} << 30;
// The heap is reserved this far ahead for huge pages (below the trim
// threshold, so that it stays); untouched, it costs address space only.
constexpr size_t kHeapReserve = size_t{512} << 20;
constexpr uintptr_t kHugePage = uintptr_t{2} << 20;

}  // namespace

void ConfigureHeap() {
  // glibc gives blocks above 128 KiB back to the system and takes fresh
  // pages for the next one: keep blocks up to 256 MiB in the heap, and do
  // not trim it below 1 GiB.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrimThreshold));
  // One arena, so that worker threads' blocks come from the same heap.
  mallopt(M_ARENA_MAX, 1);
  // Grow the heap once by kHeapReserve (a block larger than what is left
  // at its top makes glibc extend it by the block and the pad; freed at
  // once, it stays: it is under the trim threshold) and ask for huge pages
  // over it. The pages stay untouched until a block is used.
  mallopt(M_TOP_PAD, static_cast<int>(kHeapReserve));
  void* block = std::malloc(kHugePage);
  mallopt(M_TOP_PAD, 0);
  if (block == nullptr) return;
  const uintptr_t from =
      (reinterpret_cast<uintptr_t>(block) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t to = reinterpret_cast<uintptr_t>(sbrk(0)) & ~(kHugePage - 1);
  // Only when the block came from the program's heap (not under a
  // sanitizer's allocator, say); not an error where the kernel has no
  // transparent huge pages.
  if (to > from && to - from <= kHeapReserve + kHugePage) {
    madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
  }
  std::free(block);
}

}  // namespace nullspace
