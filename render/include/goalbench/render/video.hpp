// H.264 MP4 files through FFmpeg's libraries, in process.
#pragma once

#include "goalbench/render/image.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace goalbench::render {

struct VideoOptions {
  int crf = 20;                    // x264 constant rate factor: lower is better quality and larger
  std::string preset = "veryfast";  // x264 speed preset
};

// Frames go to a temporary beside PATH (io::AtomicFile); finish() completes the file and renames it
// to PATH, so a failure (or a writer destroyed unfinished) leaves PATH as it was, and the temporary
// is removed. The MP4
// holds exactly the frames added, each 1/fps long: duration = frames / fps.
class Mp4Writer {
 public:
  // Throws std::invalid_argument for a size of 0, an odd size (4:2:0 needs even sizes) or fps <= 0,
  // and std::runtime_error naming the path if it cannot be written.
  Mp4Writer(const std::filesystem::path& path, int width, int height, double fps, const VideoOptions& options = {});
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Throws std::invalid_argument if the image's size is not the video's.
  void add_frame(const Image& image);
  void finish();
  int frames() const;
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace goalbench::render
