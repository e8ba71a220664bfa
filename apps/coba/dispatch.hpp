// The front `coba` links only the light modules, because loading the 29 shared
// libraries of CBC, Ipopt and NLopt made every start cost ~9 ms more (13.5 ms
// against 4.8 ms for `coba --version`); every other command line runs in
// `coba-full`, for ~5 ms more than running it directly.
#pragma once

namespace coba::apps {

/// Replaces this process by the full executable with the same argv (argv[0]
/// unchanged, so usage lines still read `coba`): beside the front, else at
/// `<front's dir>/../libexec/coba/coba-full` (the install layout). Returns
/// only when that fails, after saying why on stderr: kExitInternal.
int exec_full_executable(char** argv);

}  // namespace coba::apps
