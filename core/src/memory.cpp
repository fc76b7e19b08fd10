#include "basin/internal/memory.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace basin {

namespace {
constexpr uintptr_t kHuge = uintptr_t(2) << 20;
// From 1 MB on, one or two 2 MB faults are cheaper than the 256-512 faults of 4 KB pages (what one costs:
// bench/README.md); per-vertex int arrays at 1M faces are 1.9 MB.
constexpr size_t kMinAdvised = size_t(1) << 20;
}  // namespace

void advise_huge_pages(const void* data, size_t bytes) {
  // A 1M-face topology is about 150 MB of fresh memory; touched 4 KB at a time its page faults cost more than
  // all of the arithmetic (bench/README.md, Segmentation: BM_Topology with and without 2 MB pages).
  if (bytes < kMinAdvised) return;
  // The advice covers every 2 MB page the array overlaps. Arrays below glibc's mmap threshold lie in the heap
  // side by side, and a page shared by two of them would otherwise be left to 4 KB faults at both of its ends
  // (about 512 faults per array). What is flagged beyond the array is a neighbouring block's memory, for
  // which the advice only says that huge pages are welcome; addresses outside any mapping are skipped by the
  // kernel.
  const uintptr_t begin = reinterpret_cast<uintptr_t>(data) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes + kHuge - 1) & ~(kHuge - 1);
#ifdef MADV_HUGEPAGE
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

size_t large_capacity_bytes(size_t bytes) {
  if (bytes < kMinAdvised) return bytes;
  // glibc maps a large block as its request plus a 16-byte header, rounded up to 4 KB; 32 bytes of slack keep
  // that at a whole number of 2 MB pages (Linux aligns such anonymous mappings to 2 MB since 6.7).
  constexpr size_t kSlack = 32;
  const size_t pages = (bytes + kSlack + kHuge - 1) / kHuge;
  return pages * kHuge - kSlack;
}

}  // namespace basin
