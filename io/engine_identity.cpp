#include "io/engine_identity.hpp"

#include <cstdint>
#include <fstream>
#include <vector>

#include <fmt/format.h>

namespace wetbed::io {

namespace {

std::string compute() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  std::string unknown = std::string(WETBED_VERSION) + " exe:unknown";
  if (!in) return unknown;
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, 64 bits
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize k = 0; k < n; ++k) {
      h ^= static_cast<unsigned char>(buffer[static_cast<std::size_t>(k)]);
      h *= 0x100000001b3ull;
    }
  }
  if (in.bad()) return unknown;
  return fmt::format("{} exe:{:016x}", WETBED_VERSION, h);
}

}  // namespace

const std::string& engine_identity() {
  static const std::string id = compute();
  return id;
}

}  // namespace wetbed::io
