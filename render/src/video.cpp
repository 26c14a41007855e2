#include "goalbench/render/video.hpp"

#include "goalbench/io/atomic_file.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>
#include <stdexcept>
#include <string>

namespace goalbench::render {
namespace {

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct Mp4Writer::Impl {
  std::filesystem::path path;
  std::optional<io::AtomicFile> file;
  int width = 0, height = 0, frames = 0;
  bool finished = false;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;

  // Encoding runs on a worker thread, overlapping the drawing of the next frames: add_frame
  // hands over a copy of the image (at most kQueued wait), the worker converts, encodes and
  // writes. A failure there is rethrown by the next add_frame or finish.
  static constexpr std::size_t kQueued = 3;
  std::thread worker;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Image> queue;
  std::vector<Image> spare;  // images the worker is done with, reused to avoid allocation
  bool closing = false;
  std::exception_ptr error;

  void encode(const Image& image, int index) {
    int r = av_frame_make_writable(frame);
    if (r < 0) fail("frame buffer", r);
    const std::uint8_t* source[1] = {image.rgba.data()};
    const int stride[1] = {4 * image.width};
    sws_scale(convert, source, stride, 0, image.height, frame->data, frame->linesize);
    frame->pts = index;
    r = avcodec_send_frame(codec, frame);
    if (r < 0) fail("encoding", r);
    drain();
  }

  void run() {
    int index = 0;
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return closing || !queue.empty(); });
      if (queue.empty()) return;  // closing, and everything is encoded
      Image image = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      changed.notify_all();
      std::exception_ptr failure;
      try {
        if (!error) encode(image, index++);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      if (failure) error = failure;
      spare.push_back(std::move(image));
      changed.notify_all();
    }
  }

  // Stops the worker after it has encoded what is queued; rethrows its failure.
  void stop_worker() {
    if (!worker.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    changed.notify_all();
    worker.join();
  }

  [[noreturn]] void fail(const std::string& what, int code) const {
    throw std::runtime_error("video '" + path.string() + "': " + what + ": " + av_error(code));
  }

  // Moves every packet the encoder has ready into the file.
  void drain() {
    while (true) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("encoding", r);
      if (packet->duration == 0) packet->duration = 1;  // one frame, in the codec's time base
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int w = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (w < 0) fail("writing", w);
    }
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue.clear();  // unfinished: what is not encoded yet is dropped with the file
    }
    stop_worker();
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    // The AtomicFile removes the temporary unless finish() renamed it.
  }
};

Mp4Writer::Mp4Writer(const std::filesystem::path& path, int width, int height, double fps, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& v = *impl_;
  v.path = path;
  v.width = width;
  v.height = height;
  const std::string where = "video '" + path.string() + "': ";
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(where + "size " + std::to_string(width) + "x" + std::to_string(height) +
                                " (width and height must be at least 2)");
  if (width % 2 || height % 2)
    throw std::invalid_argument(where + "size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": H.264 with 4:2:0 colour needs an even width and height");
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument(where + "frame rate " + std::to_string(fps) + " (must be > 0)");
  const AVRational rate = av_d2q(fps, 100000);
  // libx264 reports its settings and statistics for every file at the default level.
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  v.file.emplace(path);
  const std::string tmp = v.file->temporary().string();

  int r = avformat_alloc_output_context2(&v.format, nullptr, "mp4", tmp.c_str());
  if (r < 0 || !v.format) v.fail("creating the MP4 container", r);
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!h264) throw std::runtime_error(where + "this FFmpeg has no H.264 encoder");
  v.stream = avformat_new_stream(v.format, nullptr);
  v.codec = avcodec_alloc_context3(h264);
  if (!v.stream || !v.codec) throw std::runtime_error(where + "out of memory");
  v.codec->width = width;
  v.codec->height = height;
  v.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  v.codec->time_base = av_inv_q(rate);
  v.codec->framerate = rate;
  v.codec->max_b_frames = 0;  // no reordering: packets in frame order, no edit-list offset
  v.codec->gop_size = std::max(1, static_cast<int>(std::lround(2 * fps)));
  if (v.format->oformat->flags & AVFMT_GLOBALHEADER) v.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (std::string(h264->name) == "libx264") {
    av_opt_set(v.codec->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(v.codec->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
  }
  r = avcodec_open2(v.codec, h264, nullptr);
  if (r < 0) v.fail("opening the H.264 encoder", r);
  r = avcodec_parameters_from_context(v.stream->codecpar, v.codec);
  if (r < 0) v.fail("setting the stream parameters", r);
  v.stream->time_base = v.codec->time_base;
  v.stream->avg_frame_rate = rate;
  r = avio_open(&v.format->pb, tmp.c_str(), AVIO_FLAG_WRITE);
  if (r < 0) throw std::runtime_error("cannot write video '" + path.string() + "': " + av_error(r));
  r = avformat_write_header(v.format, nullptr);
  if (r < 0) v.fail("writing the MP4 header", r);

  v.frame = av_frame_alloc();
  v.packet = av_packet_alloc();
  if (!v.frame || !v.packet) throw std::runtime_error(where + "out of memory");
  v.frame->format = AV_PIX_FMT_YUV420P;
  v.frame->width = width;
  v.frame->height = height;
  r = av_frame_get_buffer(v.frame, 0);
  if (r < 0) v.fail("allocating a frame", r);
  v.convert = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                             nullptr, nullptr);
  if (!v.convert) throw std::runtime_error(where + "no RGBA to YUV 4:2:0 conversion");
  v.worker = std::thread([&v] { v.run(); });
}

Mp4Writer::~Mp4Writer() = default;

void Mp4Writer::add_frame(const Image& image) {
  Impl& v = *impl_;
  if (v.finished) throw std::logic_error("video '" + v.path.string() + "': add_frame after finish");
  if (image.width != v.width || image.height != v.height)
    throw std::invalid_argument("video '" + v.path.string() + "': a " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " frame in a " + std::to_string(v.width) + "x" +
                                std::to_string(v.height) + " video");
  std::unique_lock<std::mutex> lock(v.mutex);
  v.changed.wait(lock, [&] { return v.queue.size() < Impl::kQueued || v.error; });
  if (v.error) std::rethrow_exception(v.error);
  Image copy;
  if (!v.spare.empty()) {
    copy = std::move(v.spare.back());
    v.spare.pop_back();
  }
  copy.width = image.width;
  copy.height = image.height;
  copy.rgba.assign(image.rgba.begin(), image.rgba.end());
  v.queue.push_back(std::move(copy));
  ++v.frames;
  lock.unlock();
  v.changed.notify_all();
}

void Mp4Writer::finish() {
  Impl& v = *impl_;
  if (v.finished) return;
  v.stop_worker();
  if (v.error) std::rethrow_exception(v.error);
  int r = avcodec_send_frame(v.codec, nullptr);  // flush
  if (r < 0) v.fail("flushing the encoder", r);
  v.drain();
  r = av_write_trailer(v.format);
  if (r < 0) v.fail("writing the MP4 index", r);
  r = avio_closep(&v.format->pb);
  if (r < 0) v.fail("closing", r);
  v.file->commit();
  v.finished = true;
}

int Mp4Writer::frames() const { return impl_->frames; }
const std::filesystem::path& Mp4Writer::path() const { return impl_->path; }

}  // namespace goalbench::render
