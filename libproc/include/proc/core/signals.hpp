// Cancellation: on SIGINT, SIGTERM or SIGHUP the handler removes every
// registered temporary file (unlink is async-signal-safe) and exits with
// 128 + the signal number, so an interrupted run never leaves a half-written
// file behind. io's atomic writers register their temporary files here.
#pragma once

#include <string>

namespace proc {

/// Installs the handlers (idempotent). The CLI calls it at start-up.
void installSignalHandlers();

/// Registers a file (or an empty temporary folder) to remove if a signal arrives; returns a slot for
/// unregisterTempFile. At most 64 at once (throws Error(kInternal) beyond).
int registerTempFile(const std::string& path);
void unregisterTempFile(int slot);

}  // namespace proc
