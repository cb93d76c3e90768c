#pragma once
// `wetbed report RUN.h5 [RUN.h5 ...] [--json]`: the headline figures of runs (MODEL.md 7),
// one column per run, from each file's /analysis and /summary.
#include <string>
#include <vector>

namespace wetbed::io {

// Returns the exit code: 0, or 2 when a file is no readable run file.
int run_report(const std::vector<std::string>& files, bool json);

}  // namespace wetbed::io
