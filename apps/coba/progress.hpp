// Whether a command draws its progress bar on stderr (`coba gap`, `coba
// sweep`): only on a terminal, where "\r" redraws the line in place; a pipe or
// a log would collect every redraw. --progress asks for it anyway.
#pragma once

#include <unistd.h>

namespace coba::apps {

inline bool show_progress(bool asked) { return asked || isatty(STDERR_FILENO) != 0; }

}  // namespace coba::apps
