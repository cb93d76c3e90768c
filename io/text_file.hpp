#pragma once
// Small output files written whole: under a temporary name, then renamed over the old
// one, so a reader sees the old file or the new, never half of one; a failed write (a
// full disk) leaves no temporary file behind and says why.
#include <stdexcept>
#include <string>

namespace wetbed::io {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError naming the file and the system's reason.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace wetbed::io
