#include "capture/media_file.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/error.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <system_error>

#include "core/error.h"
#include "core/input_limits.h"

namespace vocalip::capture_detail {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

Error too_long(const std::filesystem::path& path) {
  return Error("video is longer than " + std::to_string(int(limits::kMediaSeconds / 3600)) +
               " hours, the most vocalip reads: " + quoted(path) + "; split the recording");
}

std::string ffmpeg_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// ffmpeg logs every damaged macroblock to stderr; the user gets our one-line errors instead.
void silence_ffmpeg_log() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

struct FormatCloser {
  void operator()(AVFormatContext* context) const { avformat_close_input(&context); }
};
struct CodecFreer {
  void operator()(AVCodecContext* context) const { avcodec_free_context(&context); }
};
struct PacketFreer {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct FrameFreer {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct ScalerFreer {
  void operator()(SwsContext* context) const { sws_freeContext(context); }
};
struct ResamplerFreer {
  void operator()(SwrContext* context) const { swr_free(&context); }
};
using FormatContext = std::unique_ptr<AVFormatContext, FormatCloser>;
using CodecContext = std::unique_ptr<AVCodecContext, CodecFreer>;
using Packet = std::unique_ptr<AVPacket, PacketFreer>;
using Frame = std::unique_ptr<AVFrame, FrameFreer>;
using Scaler = std::unique_ptr<SwsContext, ScalerFreer>;
using Resampler = std::unique_ptr<SwrContext, ResamplerFreer>;

FormatContext open_media(const std::filesystem::path& path) {
  silence_ffmpeg_log();
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw Error("video file not found: " + quoted(path) + "; check the path");
  if (std::filesystem::is_directory(path, error)) throw Error("video path is a folder, not a file: " + quoted(path));
  AVFormatContext* raw = nullptr;
  if (int status = avformat_open_input(&raw, path.c_str(), nullptr, nullptr); status < 0)
    throw Error("not a video file that can be read: " + quoted(path) + " (" + ffmpeg_message(status) +
                "); use a common format such as MP4, MKV, AVI or MPEG");
  FormatContext context(raw);
  if (int status = avformat_find_stream_info(context.get(), nullptr); status < 0)
    throw Error("video file is corrupt: " + quoted(path) + " (" + ffmpeg_message(status) + "); re-export or re-encode it");
  return context;
}

// The file's own clock origin: timings made from its audio count from here.
double file_start_seconds(const AVFormatContext& context) {
  return context.start_time == AV_NOPTS_VALUE ? 0.0 : double(context.start_time) / AV_TIME_BASE;
}

double stream_seconds(const AVStream& stream, int64_t timestamp) { return double(timestamp) * av_q2d(stream.time_base); }

// Decodes the frames of one stream of an open file, pulling packets as the decoder needs them.
class StreamDecoder {
 public:
  StreamDecoder(AVFormatContext& format, int stream_index, const std::filesystem::path& path)
      : format_(format), stream_index_(stream_index), packet_(av_packet_alloc()) {
    const AVCodecParameters& parameters = *format.streams[stream_index]->codecpar;
    const AVCodec* codec = avcodec_find_decoder(parameters.codec_id);
    if (!codec)
      throw Error("no decoder for the " + std::string(avcodec_get_name(parameters.codec_id)) + " stream of " + quoted(path) +
                  "; re-encode the video (for example to H.264 in MP4)");
    codec_.reset(avcodec_alloc_context3(codec));
    if (!codec_ || !packet_) throw Error("out of memory while opening " + quoted(path));
    if (avcodec_parameters_to_context(codec_.get(), &parameters) < 0 || avcodec_open2(codec_.get(), codec, nullptr) < 0)
      throw Error("cannot open the " + std::string(codec->name) + " decoder for " + quoted(path) + "; the stream may be corrupt");
    codec_->pkt_timebase = format.streams[stream_index]->time_base;
  }

  const AVCodecContext& codec() const { return *codec_; }

  // The next decoded frame into `frame`; false once the stream (and the decoder's delay) is exhausted.
  bool next(AVFrame& frame) {
    while (true) {
      int status = avcodec_receive_frame(codec_.get(), &frame);
      if (status == 0) return true;
      // End of stream, or a decoder that failed past recovery: either way there is nothing more to show.
      if (status != AVERROR(EAGAIN)) return false;
      feed_decoder();
    }
  }

 private:
  void feed_decoder() {
    while (!flushing_) {
      if (av_read_frame(&format_, packet_.get()) < 0) {
        // End of file or unreadable remainder (a truncated file): drain what the decoder still holds.
        avcodec_send_packet(codec_.get(), nullptr);
        flushing_ = true;
        return;
      }
      bool ours = packet_->stream_index == stream_index_;
      // A damaged packet is rejected (AVERROR_INVALIDDATA) and skipped; the next one decodes again.
      bool accepted = ours && avcodec_send_packet(codec_.get(), packet_.get()) == 0;
      av_packet_unref(packet_.get());
      if (accepted) return;
    }
  }

  AVFormatContext& format_;
  int stream_index_;
  CodecContext codec_;
  Packet packet_;
  bool flushing_ = false;
};

int find_stream(AVFormatContext& context, AVMediaType type) {
  return av_find_best_stream(&context, type, -1, -1, nullptr, 0);
}

}  // namespace

struct GrayFrameReader::Impl {
  std::filesystem::path path;
  FormatContext format;
  int stream_index = -1;
  std::unique_ptr<StreamDecoder> decoder;
  Frame decoded{av_frame_alloc()};
  Scaler scaler;
  double origin = 0;
  double frame_interval = 0.04;  // seconds; only used where a frame carries no timestamp
  double last_time = -1;
  int expected_frames = 0;

  explicit Impl(const std::filesystem::path& video) : path(video), format(open_media(video)) {
    stream_index = find_stream(*format, AVMEDIA_TYPE_VIDEO);
    if (stream_index < 0)
      throw Error("no video stream in " + quoted(video) + "; capture needs a video of the speaker's face");
    decoder = std::make_unique<StreamDecoder>(*format, stream_index, video);
    if (!decoded) throw Error("out of memory while opening " + quoted(video));
    origin = file_start_seconds(*format);
    const AVStream& stream = *format->streams[stream_index];
    AVRational rate = av_guess_frame_rate(format.get(), format->streams[stream_index], nullptr);
    if (rate.num > 0 && rate.den > 0) frame_interval = 1.0 / av_q2d(rate);
    if (format->duration > 0 && double(format->duration) / AV_TIME_BASE > limits::kMediaSeconds)
      throw too_long(video);
    if (stream.nb_frames > 0)
      expected_frames = int(std::min<int64_t>(stream.nb_frames, std::numeric_limits<int>::max()));
    else if (format->duration > 0)
      expected_frames = int(std::lround(double(format->duration) / AV_TIME_BASE / frame_interval));
  }

  // Presentation time on the file clock, strictly increasing (a frame without a usable timestamp is placed one
  // frame interval after the previous one).
  double frame_time() {
    int64_t timestamp = decoded->best_effort_timestamp;
    double time = timestamp == AV_NOPTS_VALUE ? last_time + frame_interval
                                              : stream_seconds(*format->streams[stream_index], timestamp) - origin;
    if (last_time >= 0 && time <= last_time) time = last_time + frame_interval;
    last_time = time;
    return time;
  }

  void convert_to_gray(GrayFrame& out) {
    out.width = decoded->width;
    out.height = decoded->height;
    // Recreated when the picture size or format changes mid-stream; SWS_BICUBIC as ffmpeg's scale filter, so
    // that the luma range conversion matches `ffmpeg -pix_fmt gray`, the decoding of the GRID lip CSVs.
    scaler.reset(sws_getCachedContext(scaler.release(), decoded->width, decoded->height, AVPixelFormat(decoded->format),
                                      decoded->width, decoded->height, AV_PIX_FMT_GRAY8, SWS_BICUBIC, nullptr, nullptr,
                                      nullptr));
    if (!scaler) throw Error("cannot convert the video's pixel format to grayscale");
    out.pixels.resize(size_t(out.width) * out.height);
    uint8_t* planes[4] = {out.pixels.data(), nullptr, nullptr, nullptr};
    int strides[4] = {out.width, 0, 0, 0};
    sws_scale(scaler.get(), decoded->data, decoded->linesize, 0, decoded->height, planes, strides);
  }
};

GrayFrameReader::GrayFrameReader(const std::filesystem::path& video) : impl_(std::make_unique<Impl>(video)) {}
GrayFrameReader::~GrayFrameReader() = default;

int GrayFrameReader::expected_frames() const { return impl_->expected_frames; }

bool GrayFrameReader::next(GrayFrame& frame) {
  if (!impl_->decoder->next(*impl_->decoded)) return false;
  frame.time = impl_->frame_time();
  if (frame.time > limits::kMediaSeconds) throw too_long(impl_->path);
  if (impl_->decoded->width > limits::kVideoSide || impl_->decoded->height > limits::kVideoSide)
    throw Error("video pictures of " + std::to_string(impl_->decoded->width) + "x" +
                std::to_string(impl_->decoded->height) + " are larger than " + std::to_string(limits::kVideoSide) +
                " pixels a side: " + quoted(impl_->path) + "; scale the video down");
  frame.damaged = (impl_->decoded->flags & AV_FRAME_FLAG_CORRUPT) != 0 || impl_->decoded->decode_error_flags != 0;
  impl_->convert_to_gray(frame);
  av_frame_unref(impl_->decoded.get());
  return true;
}

namespace {

// Converts decoded audio frames of any sample format to interleaved float at the stream's own rate and
// channel count; downmixing and resampling to 16 kHz are left to audio/, as for audio files.
class FloatConverter {
 public:
  FloatConverter(const AVFrame& first, const std::filesystem::path& path) : channels_(first.ch_layout.nb_channels) {
    SwrContext* raw = nullptr;
    // ffmpeg 5.1 takes the layouts as non-const pointers (it only reads them): pass a copy.
    AVChannelLayout layout{};
    av_channel_layout_copy(&layout, &first.ch_layout);
    int status = swr_alloc_set_opts2(&raw, &layout, AV_SAMPLE_FMT_FLT, first.sample_rate, &layout,
                                     AVSampleFormat(first.format), first.sample_rate, 0, nullptr);
    av_channel_layout_uninit(&layout);
    if (status < 0 || swr_init(raw) < 0) {
      swr_free(&raw);
      throw Error("cannot convert the audio of " + quoted(path) + " (unsupported sample format)");
    }
    resampler_.reset(raw);
  }

  int channels() const { return channels_; }

  void append(const AVFrame& frame, std::vector<float>& interleaved) {
    size_t start = interleaved.size();
    interleaved.resize(start + size_t(frame.nb_samples) * channels_);
    uint8_t* out[1] = {reinterpret_cast<uint8_t*>(interleaved.data() + start)};
    int converted = swr_convert(resampler_.get(), out, frame.nb_samples, const_cast<const uint8_t**>(frame.extended_data),
                                frame.nb_samples);
    interleaved.resize(start + size_t(std::max(converted, 0)) * channels_);
  }

 private:
  int channels_;
  Resampler resampler_;
};

}  // namespace

Audio decode_audio_track(const std::filesystem::path& video) {
  FormatContext format = open_media(video);
  int stream_index = find_stream(*format, AVMEDIA_TYPE_AUDIO);
  if (stream_index < 0)
    throw Error("video has no audio track: " + quoted(video) + "; give the recording's audio as a separate file");
  StreamDecoder decoder(*format, stream_index, video);
  Frame frame(av_frame_alloc());
  if (!frame) throw Error("out of memory while reading " + quoted(video));

  std::unique_ptr<FloatConverter> converter;
  std::vector<float> interleaved;
  int sample_rate = 0;
  while (decoder.next(*frame)) {
    // A stream whose format changes midway would need a new converter; such files are rare enough to
    // keep the first format's samples only and drop the rest rather than mix formats.
    if (!converter) {
      converter = std::make_unique<FloatConverter>(*frame, video);
      sample_rate = frame->sample_rate;
      double delay = frame->best_effort_timestamp == AV_NOPTS_VALUE
                         ? 0.0
                         : stream_seconds(*format->streams[stream_index], frame->best_effort_timestamp) - file_start_seconds(*format);
      if (delay > limits::kMediaSeconds) throw too_long(video);
      interleaved.assign(size_t(std::max(0.0, delay) * sample_rate) * converter->channels(), 0.0f);
    }
    if (frame->sample_rate == sample_rate && frame->ch_layout.nb_channels == converter->channels())
      converter->append(*frame, interleaved);
    if (double(interleaved.size()) / converter->channels() / sample_rate > limits::kMediaSeconds) throw too_long(video);
    av_frame_unref(frame.get());
  }
  if (!converter) throw Error("the audio track of " + quoted(video) + " has no decodable samples (corrupt or truncated)");
  return to_mono_resampled(interleaved, converter->channels(), sample_rate);
}

}  // namespace vocalip::capture_detail
