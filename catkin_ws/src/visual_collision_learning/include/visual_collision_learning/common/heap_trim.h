#pragma once

#include <cstddef>

namespace visual_collision_learning {

/// Hands the free pages of every malloc arena back to the system (glibc's malloc_trim(0)).
///
/// Why: a nodelet manager runs many threads that allocate and free megabyte-sized images, feature sets and SIFT
/// pyramids. glibc keeps freed memory in each thread's arena and, once a large block has been freed, serves blocks
/// up to that size from the arenas rather than by mmap; the manager's resident memory then climbs for hours with
/// nothing leaked (make soak, heaptrack). Trimming now and then returns those pages at the cost of a walk over the
/// free lists, where a fixed small mmap threshold (MALLOC_MMAP_THRESHOLD_) would slow every SIFT frame by a quarter.
/// @returns whether any memory was returned; false where the C library has no malloc_trim.
bool releaseFreeHeap();

/// This process's resident memory [bytes] from /proc/self/statm; 0 where there is none.
std::size_t residentBytes();

}  // namespace visual_collision_learning
