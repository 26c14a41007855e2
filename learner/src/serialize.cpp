#include "goalbench/learner/serialize.hpp"

#include "goalbench/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

namespace goalbench::learner {
namespace {

std::uint64_t fnv1a64(const unsigned char* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string error_text() { return std::strerror(errno); }

}  // namespace

void write_checked_file(const std::string& path, const char (&magic)[9], const std::vector<unsigned char>& payload) {
  ByteWriter out;
  out.put_bytes(magic, 8);
  out.put<std::uint64_t>(payload.size());
  out.put_bytes(payload.data(), payload.size());
  out.put<std::uint64_t>(fnv1a64(payload.data(), payload.size()));
  io::atomic_write(path, std::string_view(reinterpret_cast<const char*>(out.bytes().data()), out.bytes().size()));
}

std::vector<unsigned char> read_checked_file(const std::string& path, const char (&magic)[9]) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + error_text());
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 || std::memcmp(bytes.data(), magic, 8) != 0)
    throw std::runtime_error("'" + path + "' is not a " + std::string(magic, 8) + " file (wrong magic bytes)");
  if (bytes.size() < 16) throw std::runtime_error("'" + path + "' is truncated (no length field)");
  std::uint64_t length = 0;
  std::memcpy(&length, bytes.data() + 8, 8);
  const std::uint64_t have = bytes.size() - 16;
  if (have < 8 || length != have - 8)
    throw std::runtime_error("'" + path + "' is truncated or has trailing bytes: its header says " +
                             std::to_string(length) + " payload bytes, the file holds " +
                             std::to_string(have >= 8 ? have - 8 : 0));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + 16 + length, 8);
  if (stored != fnv1a64(bytes.data() + 16, length))
    throw std::runtime_error("'" + path + "' is corrupt: checksum mismatch");
  return {bytes.begin() + 16, bytes.begin() + 16 + static_cast<std::ptrdiff_t>(length)};
}

}  // namespace goalbench::learner
