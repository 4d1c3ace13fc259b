// The kernel cache's entries linked on a thread of their own: a process
// that compiled an expression runs its kernels from the JIT at once, and
// the entry for later processes is linked while it works (cached_kernels.h).
#pragma once

#include <functional>

namespace isocloud::codegen {

// Runs `write` on the cache's writing thread, after those queued before it,
// one at a time (here where no thread can be started); what it throws is
// dropped, with the entry. The writes left at exit are finished first; a
// forked child has none of its parent's.
void write_entry_later(std::function<void()> write);

}  // namespace isocloud::codegen
