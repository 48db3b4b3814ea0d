// Removal of temporary output files when SIGINT, SIGTERM or SIGHUP ends the
// process (SIGKILL cannot be caught: base/atomic_file.h names what it may
// leave behind).
//
// A fixed registry of paths that an async-signal-safe handler unlinks before
// re-raising the signal with its default disposition, so the exit status
// still says which signal ended the program. Only signals whose action was
// the default one (end the process) when the first file was registered are
// caught: ignored ones (nohup) stay ignored, and a host program's handlers
// (the Python module's SIGINT, a controller's) are left in place.
#ifndef NULLSPACE_BASE_SIGNAL_CLEANUP_H_
#define NULLSPACE_BASE_SIGNAL_CLEANUP_H_

#include <string>

namespace nullspace::internal {

// Most temporary files registered at once; later ones are not removed on a
// signal (they are still removed on errors and normal exit).
constexpr int kMaxRegisteredTemporaries = 64;
// Longest path registered (longer ones are not removed on a signal).
constexpr int kMaxRegisteredPathBytes = 4096;

// Registers `path` for removal on a signal and installs the handlers on the
// first call. Returns a slot for UnregisterTemporaryFile, or -1 when the
// registry is full or the path too long.
int RegisterTemporaryFile(const std::string& path);

// The file of `slot` was renamed or removed: forget it. -1 is ignored.
void UnregisterTemporaryFile(int slot);

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_SIGNAL_CLEANUP_H_
