#include <malloc.h>

#include "app/app.h"

int main(int argc, char** argv) {
  // Freed memory stays in the process for the next frame (issue 15): each
  // frame's ~19 MB of image buffers was handed back to the kernel and faulted
  // in again, at ~10 µs a 4 KB page on the VM measured (docs/performance.md),
  // which cost fig5_2's frame ~10 %. Blocks up to 32 MB (glibc's most) come
  // from the heap, not mmap, and the heap's free top is kept up to 1 GB.
  // Peak memory is unchanged: the memory kept is what the next frame reuses.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return wingbeat::app::run(argc, argv);
}
