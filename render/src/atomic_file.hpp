// Internal: a file written under a temporary name and renamed to its final name on success.
#pragma once

#include <filesystem>
#include <string>

namespace goalbench::render::detail {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path)
      : final_(std::move(final_path)), temporary_(final_.string() + ".tmp") {}
  ~AtomicFile() {
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(temporary_, ec);
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Renames the temporary to the final name; throws std::runtime_error naming both.
  void commit() {
    std::error_code ec;
    std::filesystem::rename(temporary_, final_, ec);
    if (ec) throw std::runtime_error("cannot rename '" + temporary_.string() + "' to '" + final_.string() + "': " + ec.message());
    committed_ = true;
  }

 private:
  std::filesystem::path final_, temporary_;
  bool committed_ = false;
};

}  // namespace goalbench::render::detail
