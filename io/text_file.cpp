#include "io/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace wetbed::io {

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  errno = 0;
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) {
      out << text;
      out.flush();
      ok = static_cast<bool>(out);
    }
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    const std::string why = ec ? ec.message() : errno ? std::strerror(errno) : "write failed";
    std::filesystem::remove(tmp, ec);
    throw OutputError("cannot write " + path + ": " + why);
  }
}

}  // namespace wetbed::io
