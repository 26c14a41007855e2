// MP4 files decode back (libavformat, libavcodec) with the frames, size and duration written, and
// failures leave nothing under the final name.
#include "goalbench/render/episode.hpp"
#include "goalbench/render/video.hpp"
#include "goalbench/tasks/registry.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <cstdlib>
#include <fstream>

namespace goalbench::render {
namespace {

using testing::TempDir;

struct Decoded {
  int width = 0, height = 0, frames = 0;
  double duration = 0.0;    // seconds, from the stream
  double frame_rate = 0.0;  // the stream's average
  std::string codec;
  std::vector<int> centre_luma;  // Y of the centre pixel of each frame, in order
  Image first;                   // the first frame, back in RGBA
};

Decoded decode(const std::filesystem::path& path) {
  Decoded d;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open " + path.string());
  avformat_find_stream_info(format, nullptr);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) throw std::runtime_error("no video stream");
  AVStream* stream = format->streams[index];
  d.width = stream->codecpar->width;
  d.height = stream->codecpar->height;
  d.duration = stream->duration * av_q2d(stream->time_base);
  d.frame_rate = av_q2d(stream->avg_frame_rate);
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  d.codec = codec->name;
  AVCodecContext* ctx = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(ctx, stream->codecpar);
  avcodec_open2(ctx, codec, nullptr);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(ctx, frame) == 0) {
      if (d.frames == 0) {
        d.first = Image(frame->width, frame->height);
        SwsContext* to_rgba = sws_getContext(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                                             frame->width, frame->height, AV_PIX_FMT_RGBA, SWS_BILINEAR, nullptr,
                                             nullptr, nullptr);
        std::uint8_t* planes[1] = {d.first.rgba.data()};
        const int strides[1] = {4 * frame->width};
        sws_scale(to_rgba, frame->data, frame->linesize, 0, frame->height, planes, strides);
        sws_freeContext(to_rgba);
      }
      ++d.frames;
      d.centre_luma.push_back(frame->data[0][(frame->height / 2) * frame->linesize[0] + frame->width / 2]);
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) {
      avcodec_send_packet(ctx, packet);
      receive();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(ctx, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&ctx);
  avformat_close_input(&format);
  return d;
}

Image grey(int width, int height, std::uint8_t level) {
  Image image(width, height);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = (i % 4 == 3) ? 255 : level;
  return image;
}

TEST(Mp4, DecodesBackWithTheFrameCountSizeDurationAndContent) {
  TempDir dir;
  const auto path = dir / "grey.mp4";
  {
    Mp4Writer writer(path, 64, 48, 10.0);
    for (int i = 0; i < 12; ++i) writer.add_frame(grey(64, 48, static_cast<std::uint8_t>(20 * i)));
    EXPECT_FALSE(std::filesystem::exists(path)) << "nothing under the final name before finish()";
    writer.finish();
    EXPECT_EQ(writer.frames(), 12);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(testing::holds_a_temporary(dir.path()));
  const Decoded d = decode(path);
  EXPECT_EQ(d.codec, "h264");
  EXPECT_EQ(d.width, 64);
  EXPECT_EQ(d.height, 48);
  EXPECT_EQ(d.frames, 12);
  EXPECT_NEAR(d.duration, 1.2, 1e-6);
  EXPECT_NEAR(d.frame_rate, 10.0, 1e-9);
  ASSERT_EQ(d.centre_luma.size(), 12u);
  // Video range luma of grey v: 16 + 219 v / 255, frames in the order written.
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(d.centre_luma[i], 16 + 219.0 * 20 * i / 255, 4.0) << "frame " << i;
}

TEST(Mp4, AnEpisodeVideoHasOneFramePerStepPlusOneAtTheTaskControlRate) {
  TempDir dir;
  auto env = tasks::make_env("FetchReach-v1");
  const auto policy = tasks::make_random_policy(env->spec().action_dim);
  RendererOptions options;
  options.width = 96;
  options.height = 64;
  Renderer renderer(options);
  const auto path = dir / "reach.mp4";
  const double fps = default_frame_rate(*env);
  auto sink = open_frame_sink(path.string(), 96, 64, fps);
  const auto summaries = render_episodes(*env, *policy, renderer, {}, *sink);
  sink->finish();
  const Decoded d = decode(path);
  EXPECT_EQ(d.frames, summaries.at(0).length + 1);
  EXPECT_EQ(d.width, 96);
  EXPECT_EQ(d.height, 64);
  EXPECT_NEAR(d.duration, (summaries[0].length + 1) / 25.0, 1e-6);
}

TEST(Mp4, TheVideoShowsTheRenderedPictureTheRightWayUp) {
  // A rendered Fetch frame, encoded and decoded: close to the original everywhere (H.264 is
  // lossy), and far from the original turned upside down.
  TempDir dir;
  auto env = tasks::make_env("FetchPush-v1");
  env->reset(0);
  RendererOptions options;
  options.width = 160;
  options.height = 120;
  Renderer renderer(options);
  Image frame;
  render_env_frame(renderer, *env, camera_by_name(env->world(), "", 160.0 / 120), frame);
  draw_caption(frame, "FetchPush-v1");
  const auto path = dir / "push.mp4";
  {
    Mp4Writer writer(path, 160, 120, 25.0);
    for (int i = 0; i < 3; ++i) writer.add_frame(frame);
    writer.finish();
  }
  const Decoded d = decode(path);
  ASSERT_EQ(d.first.width, 160);
  ASSERT_EQ(d.first.height, 120);
  auto mean_difference = [&](bool flipped) {
    double sum = 0;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x)
        for (int c = 0; c < 3; ++c) sum += std::abs(d.first.pixel(x, y)[c] - frame.pixel(x, flipped ? 119 - y : y)[c]);
    return sum / (160 * 120 * 3);
  };
  EXPECT_LT(mean_difference(false), 6.0);
  EXPECT_GT(mean_difference(true), 3 * mean_difference(false));
  if (const char* keep = std::getenv("GOALBENCH_KEEP_DECODED")) write_png(keep, d.first);
}

TEST(Mp4, BadInputIsRefusedNamingTheProblemAndLeavesNoFile) {
  TempDir dir;
  { std::ofstream(dir / "plain_file") << "x"; }
  const auto unwritable = dir / "plain_file" / "v.mp4";
  try {
    Mp4Writer writer(unwritable, 64, 48, 25);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable.string()), std::string::npos) << e.what();
  }
  const auto path = dir / "v.mp4";
  EXPECT_THROW(Mp4Writer(path, 0, 48, 25), std::invalid_argument);
  try {
    Mp4Writer writer(path, 63, 48, 25);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("63x48"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Mp4Writer(path, 64, 48, 0), std::invalid_argument);
  {
    Mp4Writer writer(path, 64, 48, 25);
    EXPECT_THROW(writer.add_frame(grey(32, 48, 0)), std::invalid_argument);
    writer.add_frame(grey(64, 48, 100));
    // Destroyed unfinished (as when an exception unwinds): the temporary goes too.
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1)
      << "only the plain file";
}

}  // namespace
}  // namespace goalbench::render
