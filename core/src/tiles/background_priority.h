// The tile loaders and the window's worker run below the frame's threads: on a machine with few cores (and a
// software rasteriser drawing on them) a window being prepared would otherwise slow the frames around it.
#pragma once

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace krajina::tiles {

// Lowers the calling thread's scheduling priority (Linux: nice 10 for this thread alone); elsewhere nothing.
inline void lowerThisThreadsPriority() {
#if defined(__linux__)
  (void)setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), 10);
#endif
}

}  // namespace krajina::tiles
