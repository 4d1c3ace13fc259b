// The kernel cache's entries linked on a thread of their own: a process
// that compiled an expression runs its kernels from the JIT at once, and
// the entry for later processes is linked while it works (cached_kernels.h).
#pragma once

#include <functional>

namespace isocloud::codegen {

// Runs `write` on the cache's writing thread, after those queued before it,
// one at a time (so that the linker is the one child that the signal
// handler of temporaries.h kills); what it throws is dropped, with the
// entry. The writes left at exit are finished first.
void write_entry_later(std::function<void()> write);

}  // namespace isocloud::codegen
