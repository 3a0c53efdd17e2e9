// The C API (api/vocalip.h) over the library: every call catches what the stages throw and keeps its message as
// the context's last error, so that no exception crosses into C.
#include "api/vocalip.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>

#include "audio/audio.h"
#include "batch/batch_line.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "export/exporter.h"
#include "model/default_model.h"
#include "model/model_file.h"
#include "stream/stream_warnings.h"
#include "stream/streaming_lip_sync.h"
#include "synth/synthesize.h"
#include "text/transcript.h"

#ifndef VOCALIP_VERSION
#define VOCALIP_VERSION "unknown"
#endif

struct vocalip_context {
  std::optional<vocalip::UnitModel> own_model;
  std::unique_ptr<vocalip::BatchResources> resources;  // the model, the text front ends
  vocalip::LineWorker worker;                          // the acoustic models, made on first need
  std::string last_error;
};

struct vocalip_animation {
  vocalip::Animation animation;
  std::string warning;
  std::string sound_file;  // the audio's absolute path (rhubarb-json names it), "" for samples or text alone
};

struct vocalip_stream {
  vocalip_context* context;
  vocalip::StreamingLipSync sync;
  std::unique_ptr<vocalip::StreamWarnings> warnings;  // without a transcript
  std::deque<vocalip_frame> ready;
  std::string warning;
  bool finished = false;
};

namespace {

using namespace vocalip;

// Runs body; on any exception keeps its message as the context's last error and returns failed.
template <typename Body, typename Result>
Result guarded(vocalip_context* context, Result failed, Body&& body) {
  if (!context) return failed;
  context->last_error.clear();
  try {
    return body();
  } catch (const std::bad_alloc&) {
    context->last_error = "out of memory";
  } catch (const std::exception& e) {
    context->last_error = e.what();
  } catch (...) {  // nothing may cross into C
    context->last_error = "internal error of an unknown kind";
  }
  if (context->last_error.empty()) context->last_error = "internal error without a message";
  return failed;
}

std::string lang_of(const vocalip_params& params) { return params.lang ? params.lang : "auto"; }

std::optional<std::string> transcript_of(const vocalip_params& params) {
  if (!params.text || !*params.text) return std::nullopt;
  return std::string(params.text);
}

// The caller's parameters (null: the defaults), refused before any work where the fps or the lang is not one vocalip
// takes.
vocalip_params checked(const vocalip_params* params) {
  const vocalip_params p = params ? *params : vocalip_default_params();
  if (!(p.fps >= kMinFps && p.fps <= kMaxFps))
    throw Error("fps " + std::to_string(p.fps) + " is out of range; give " + std::to_string(int(kMinFps)) + " to " +
                std::to_string(int(kMaxFps)));
  choose_language(lang_of(p), "");
  return p;
}

// params: checked.
vocalip_animation* animate(vocalip_context* context, const Audio* audio, const vocalip_params& params) {
  Progress progress;
  if (params.progress)
    progress = [&params](double done) {
      if (params.progress(done, params.user) != 0) throw Error("cancelled (the progress callback asked to stop)");
    };
  auto result = std::make_unique<vocalip_animation>();
  result->animation = animate_utterance(audio, transcript_of(params), lang_of(params), params.fps, *context->resources,
                                        context->worker, &result->warning, progress);
  if (progress) progress(1.0);
  return result.release();
}

void copy_frame(const StreamFrame& in, vocalip_frame& out) {
  out.time = in.time;
  for (int t = 0; t < VOCALIP_TARGETS; ++t) out.weights[t] = t < int(in.weights.size()) ? float(in.weights[size_t(t)]) : 0.0f;
  out.width = float(in.lip.width), out.height = float(in.lip.height);
}

void add_warnings(vocalip_stream& stream, const std::vector<std::string>& lines) {
  for (const std::string& line : lines) stream.warning += (stream.warning.empty() ? "" : "; ") + line;
}

int queue(vocalip_stream& stream, const std::vector<StreamFrame>& frames) {
  for (const StreamFrame& f : frames) copy_frame(f, stream.ready.emplace_back());
  return int(std::min<size_t>(stream.ready.size(), size_t(INT32_MAX)));
}

}  // namespace

extern "C" {

const char* vocalip_version(void) { return VOCALIP_VERSION; }

vocalip_context* vocalip_context_new(const char* model_path, char* error, size_t error_size) {
  std::string reason;
  try {
    auto context = std::make_unique<vocalip_context>();
    if (model_path) context->own_model = load_model(model_path);
    context->resources = std::make_unique<BatchResources>(context->own_model ? *context->own_model : default_model(), 30.0);
    if (error && error_size) error[0] = 0;
    return context.release();
  } catch (const std::bad_alloc&) {
    reason = "out of memory";
  } catch (const std::exception& e) {
    reason = e.what();
  } catch (...) {
    reason = "internal error of an unknown kind";
  }
  if (error && error_size) {
    const size_t n = std::min(reason.size(), error_size - 1);
    std::memcpy(error, reason.data(), n);
    error[n] = 0;
  }
  return nullptr;
}

void vocalip_context_free(vocalip_context* context) { delete context; }

const char* vocalip_last_error(const vocalip_context* context) {
  return context ? context->last_error.c_str() : "no context (vocalip_context_new failed?)";
}

vocalip_params vocalip_default_params(void) { return {nullptr, "auto", 30.0, nullptr, nullptr}; }

vocalip_animation* vocalip_animate_file(vocalip_context* context, const char* audio_path, const vocalip_params* params) {
  return guarded(context, static_cast<vocalip_animation*>(nullptr), [&] {
    const vocalip_params p = checked(params);
    if (!audio_path) return animate(context, nullptr, p);
    const Audio audio = load_audio(audio_path);
    vocalip_animation* result = animate(context, &audio, p);
    result->sound_file = std::filesystem::absolute(audio_path).string();
    return result;
  });
}

vocalip_animation* vocalip_animate_samples(vocalip_context* context, const float* samples, size_t frames, int channels,
                                           int sample_rate, const vocalip_params* params) {
  return guarded(context, static_cast<vocalip_animation*>(nullptr), [&] {
    const vocalip_params p = checked(params);
    if (!samples || frames == 0) throw Error("no samples: give at least 0.1 s of audio");
    if (channels < 1 || channels > 256) throw Error("channels must be 1 to 256, not " + std::to_string(channels));
    if (sample_rate < limits::kAudioMinRate || sample_rate > limits::kAudioMaxRate)
      throw Error("sample rate " + std::to_string(sample_rate) + " Hz is outside " + std::to_string(limits::kAudioMinRate) + "-" +
                  std::to_string(limits::kAudioMaxRate) + " Hz");
    if (double(frames) / sample_rate > limits::kMediaSeconds)
      throw Error("the audio is longer than " + std::to_string(int(limits::kMediaSeconds / 3600)) + " hours; split it");
    const std::span<const float> interleaved(samples, frames * size_t(channels));
    const auto bad = std::find_if(interleaved.begin(), interleaved.end(), [](float v) { return !std::isfinite(v); });
    if (bad != interleaved.end())
      throw Error("sample " + std::to_string(bad - interleaved.begin()) + " is not a finite number; give samples in [-1, 1]");
    const Audio audio = to_mono_resampled(std::vector<float>(interleaved.begin(), interleaved.end()), channels, sample_rate);
    if (audio.duration() < 0.1) throw Error("the audio is shorter than 0.1 s; give at least 0.1 s");
    if (is_silent(audio)) throw Error("the audio is silent (peak below -80 dBFS); check the recording or its gain");
    return animate(context, &audio, p);
  });
}

void vocalip_animation_free(vocalip_animation* animation) { delete animation; }

size_t vocalip_animation_frames(const vocalip_animation* animation) {
  return animation ? animation->animation.weights.frames() : 0;
}

double vocalip_animation_fps(const vocalip_animation* animation) { return animation ? animation->animation.weights.fps : 0; }

double vocalip_animation_duration(const vocalip_animation* animation) { return animation ? animation->animation.duration : 0; }

int vocalip_animation_weights(const vocalip_animation* animation, size_t frame, float* weights) {
  if (!animation || !weights || frame >= animation->animation.weights.frames()) return -1;
  const WeightTrack& track = animation->animation.weights;
  for (size_t t = 0; t < size_t(VOCALIP_TARGETS); ++t)
    weights[t] = t < track.weights.size() ? float(track.weights[t][frame]) : 0.0f;
  return 0;
}

int vocalip_animation_lip(const vocalip_animation* animation, size_t frame, float* width, float* height) {
  if (!animation || frame >= animation->animation.weights.frames()) return -1;
  const LipSample lip = animation->animation.lip.at(double(frame) / animation->animation.weights.fps);
  if (width) *width = float(lip.width);
  if (height) *height = float(lip.height);
  return 0;
}

const char* vocalip_animation_warning(const vocalip_animation* animation) { return animation ? animation->warning.c_str() : ""; }

size_t vocalip_animation_phones(const vocalip_animation* animation) {
  return animation ? animation->animation.timeline.segments.size() : 0;
}

const char* vocalip_animation_phone(const vocalip_animation* animation, size_t i, double* start, double* end) {
  if (!animation || i >= animation->animation.timeline.segments.size()) return nullptr;
  const PhoneSegment& segment = animation->animation.timeline.segments[i];
  if (start) *start = segment.start;
  if (end) *end = segment.end;
  return segment.phone.c_str();
}

int vocalip_animation_save(vocalip_context* context, const vocalip_animation* animation, const char* path, const char* format) {
  return guarded(context, -1, [&] {
    if (!animation) throw Error("no animation to save");
    if (!path || !*path) throw Error("no file name to save the animation as");
    ExportOptions options;
    options.sound_file = animation->sound_file;
    write_export(animation->animation, export_format_for(path, format ? format : ""), path, options);
    return 0;
  });
}

vocalip_stream* vocalip_stream_new(vocalip_context* context, const vocalip_params* params, double lookahead) {
  return guarded(context, static_cast<vocalip_stream*>(nullptr), [&]() -> vocalip_stream* {
    const vocalip_params p = checked(params);
    StreamOptions options;
    options.lookahead = lookahead;
    options.synthesis.fps = p.fps;
    const std::string lang = lang_of(p);
    const std::optional<std::string> text = transcript_of(p);
    const UnitModel& model = context->resources->model();
    if (!text) {
      options.recognised_language = choose_language(lang, "");
      return new vocalip_stream{context, StreamingLipSync(model, options), std::make_unique<StreamWarnings>(options.aligner)};
    }
    const Transcript transcript = context->resources->transcript(*text, choose_language(lang, *text));
    return new vocalip_stream{context, StreamingLipSync(model, transcript, options), nullptr};
  });
}

int vocalip_stream_push(vocalip_stream* stream, const int16_t* samples, size_t count) {
  if (!stream) return -1;
  return guarded(stream->context, -1, [&] {
    if (stream->finished) throw Error("the stream has finished; start a new one for more audio");
    if (!samples && count) throw Error("no samples (a null pointer with a count)");
    const std::span<const std::int16_t> piece(samples, count);
    const int ready = queue(*stream, stream->sync.push(piece));
    if (stream->warnings) add_warnings(*stream, stream->warnings->push(piece));
    return ready;
  });
}

int vocalip_stream_finish(vocalip_stream* stream) {
  if (!stream) return -1;
  return guarded(stream->context, -1, [&] {
    if (stream->finished) throw Error("the stream has finished already");
    stream->finished = true;
    if (stream->warnings) add_warnings(*stream, stream->warnings->finish());
    return queue(*stream, stream->sync.finish());
  });
}

const char* vocalip_stream_warning(const vocalip_stream* stream) { return stream ? stream->warning.c_str() : ""; }

size_t vocalip_stream_read(vocalip_stream* stream, vocalip_frame* frames, size_t max) {
  if (!stream || !frames) return 0;
  const size_t n = std::min(max, stream->ready.size());
  std::copy_n(stream->ready.begin(), n, frames);
  stream->ready.erase(stream->ready.begin(), stream->ready.begin() + std::ptrdiff_t(n));
  return n;
}

void vocalip_stream_free(vocalip_stream* stream) { delete stream; }

}  // extern "C"
