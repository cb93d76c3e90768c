#pragma once
// Which build of wetbed is running: its version and a hash of its own executable. A sweep
// compares it with the one a finished run recorded, so that results of another build are
// not taken as done (any change of the code gives another executable; in a Release build
// a change of comments does not, nor a rebuild of the same code at the same path; builds
// with debug information change with line numbers too). Shared libraries are not hashed.
#include <string>

namespace wetbed::io {

// "0.1.0 exe:0123456789abcdef" (FNV-1a 64 of /proc/self/exe), or "0.1.0 exe:unknown"
// where the executable cannot be read (such builds compare equal). Computed once.
const std::string& engine_identity();

}  // namespace wetbed::io
