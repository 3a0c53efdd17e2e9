#include "audio/audio.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <system_error>

#include "core/error.h"
#include "core/input_limits.h"

namespace vocalip {
namespace {

// Below this the file holds no speech to align: mirrors the 0.1 s limit in audio.h.
constexpr double kShortestDuration = 0.1;
// Frames read from the file, and frames the resampler writes, per step: large enough to amortise the calls,
// small enough that memory beyond the output itself stays constant.
constexpr sf_count_t kReadBlockFrames = 16384;
constexpr long kResampleBlockFrames = 16384;

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", seconds);
  return text;
}

// Streams mono samples through libsamplerate, appending the converted samples to an output vector, so that
// a long file is converted block by block with a fixed working buffer.
class StreamingResampler {
 public:
  StreamingResampler(int from_rate, int to_rate) : ratio_(double(to_rate) / from_rate) {
    if (from_rate == to_rate) return;  // pass-through: no converter
    int status = 0;
    // Medium quality: the band below 8 kHz, all alignment uses, is kept flat; the best mode costs 3x more.
    state_.reset(src_new(SRC_SINC_MEDIUM_QUALITY, 1, &status));
    if (!state_) throw Error(std::string("cannot start the audio resampler: ") + src_strerror(status));
  }

  void push(std::span<const float> input, bool end_of_input, std::vector<float>& output) {
    if (!state_) {
      output.insert(output.end(), input.begin(), input.end());
      return;
    }
    SRC_DATA data{};
    data.src_ratio = ratio_;
    data.end_of_input = end_of_input ? 1 : 0;
    // libsamplerate ignores a flush whose input pointer is null, even with no input frames.
    static constexpr float kNoInput = 0;
    data.data_in = input.empty() ? &kNoInput : input.data();
    data.input_frames = long(input.size());
    // At the end, keep calling until the converter has drained the samples it still holds.
    while (true) {
      block_.resize(kResampleBlockFrames);
      data.data_out = block_.data();
      data.output_frames = kResampleBlockFrames;
      if (int status = src_process(state_.get(), &data))
        throw Error(std::string("audio resampling failed: ") + src_strerror(status));
      output.insert(output.end(), block_.begin(), block_.begin() + data.output_frames_gen);
      data.data_in += data.input_frames_used;
      data.input_frames -= data.input_frames_used;
      bool input_consumed = data.input_frames == 0;
      if (input_consumed && (!end_of_input || data.output_frames_gen == 0)) break;
    }
  }

 private:
  struct StateDeleter {
    void operator()(SRC_STATE* state) const { src_delete(state); }
  };
  std::unique_ptr<SRC_STATE, StateDeleter> state_;
  double ratio_;
  std::vector<float> block_;
};

// Averages the channels of interleaved frames into mono samples (replacing the contents of mono).
void downmix(std::span<const float> interleaved, int channels, std::vector<float>& mono) {
  mono.clear();
  if (channels == 1) {
    mono.assign(interleaved.begin(), interleaved.end());
    return;
  }
  size_t frames = interleaved.size() / channels;
  mono.reserve(frames);
  for (size_t frame = 0; frame < frames; ++frame) {
    float sum = 0;
    for (int channel = 0; channel < channels; ++channel) sum += interleaved[frame * channels + channel];
    mono.push_back(sum / float(channels));
  }
}

// Resampling rings slightly past full scale on clipped input; the contract is samples in [-1, 1].
void clamp_to_full_scale(std::vector<float>& samples) {
  for (float& sample : samples) sample = std::clamp(sample, -1.0f, 1.0f);
}

struct SoundFileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SoundFile = std::unique_ptr<SNDFILE, SoundFileCloser>;

SoundFile open_sound_file(const std::filesystem::path& path, SF_INFO& info) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw Error("audio file not found: " + quoted(path) + "; check the path");
  if (std::filesystem::is_directory(path, error))
    throw Error("audio path is a folder, not a file: " + quoted(path));
  info = SF_INFO{};
  SoundFile file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    std::string reason = sf_strerror(nullptr);
    if (reason.ends_with('.')) reason.pop_back();  // the message goes inside parentheses
    throw Error("not an audio file that can be read: " + quoted(path) + " (" + reason + "); use WAV, FLAC or OGG");
  }
  return file;
}

Error too_long(const std::filesystem::path& path) {
  return Error("audio is longer than " + std::to_string(int(limits::kMediaSeconds / 3600)) + " hours, the most vocalip reads: " +
               quoted(path) + "; split the recording");
}

// Before decoding: what the header declares must lie within the limits (core/input_limits.h).
void check_declared_size(const SF_INFO& info, const std::filesystem::path& path) {
  if (info.samplerate < limits::kAudioMinRate || info.samplerate > limits::kAudioMaxRate)
    throw Error("audio sample rate " + std::to_string(info.samplerate) + " Hz is outside " +
                std::to_string(limits::kAudioMinRate) + "-" + std::to_string(limits::kAudioMaxRate) +
                " Hz: " + quoted(path) + "; the file is damaged or not speech audio");
  if (info.frames <= 0 || info.frames == SF_COUNT_MAX) return;  // unknown length: checked while decoding
  if (double(info.frames) / info.samplerate > limits::kMediaSeconds) throw too_long(path);
  if (double(info.frames) * info.channels * sizeof(float) > double(limits::kAudioDeclaredBytes))
    throw Error("audio file declares more than " + limits::size_text(limits::kAudioDeclaredBytes) +
                " of samples: " + quoted(path) + "; split the recording or mix it down to fewer channels");
}

void check_usable(const Audio& audio, const std::filesystem::path& path) {
  if (audio.samples.empty()) throw Error("audio file is empty (no samples): " + quoted(path));
  if (audio.duration() < kShortestDuration)
    throw Error("audio is too short to align (" + seconds_text(audio.duration()) + ", at least 0.1 s needed): " +
                quoted(path));
  if (is_silent(audio))
    throw Error("audio is silent (peak below -80 dBFS): " + quoted(path) + "; check the recording or its gain");
}

}  // namespace

Audio load_audio(const std::filesystem::path& path) {
  SF_INFO info;
  SoundFile file = open_sound_file(path, info);
  if (info.frames == 0) throw Error("audio file is empty (no samples): " + quoted(path));
  if (info.channels < 1 || info.samplerate < 1)
    throw Error("audio file has no channels or no sample rate: " + quoted(path));
  check_declared_size(info, path);

  Audio audio;
  // frames can be unknown (SF_COUNT_MAX) for streamed formats: reserve only for a count within the limits.
  const double declared_seconds = double(info.frames) / info.samplerate;
  if (info.frames > 0 && declared_seconds <= limits::kMediaSeconds)
    audio.samples.reserve(size_t(declared_seconds * kAlignSampleRate) + 64);
  StreamingResampler resampler(info.samplerate, kAlignSampleRate);
  // A block of about kReadBlockFrames mono frames whatever the channel count, so the buffer stays small.
  const sf_count_t block_frames = std::max<sf_count_t>(256, kReadBlockFrames / info.channels);
  std::vector<float> interleaved(size_t(block_frames) * info.channels);
  std::vector<float> mono;
  // Read until the reader returns nothing: some decoders return short blocks before the end. The header's
  // frame count is not trusted: decoding stops with an Error once the audio passes the length limit.
  while (true) {
    sf_count_t frames = sf_readf_float(file.get(), interleaved.data(), block_frames);
    if (frames < 0) throw Error("cannot read audio file " + quoted(path) + ": " + sf_strerror(file.get()));
    if (frames == 0) break;
    downmix(std::span(interleaved.data(), size_t(frames) * info.channels), info.channels, mono);
    resampler.push(mono, false, audio.samples);
    if (audio.duration() > limits::kMediaSeconds) throw too_long(path);
  }
  resampler.push({}, true, audio.samples);
  clamp_to_full_scale(audio.samples);
  check_usable(audio, path);
  return audio;
}

bool is_silent(const Audio& audio) {
  // A peak below -80 dBFS is digital silence or dither: nothing to align or recognise.
  return std::none_of(audio.samples.begin(), audio.samples.end(), [](float s) { return std::abs(s) >= 1e-4f; });
}

Audio to_mono_resampled(const std::vector<float>& interleaved, int channels, int sample_rate, int target_rate) {
  if (channels < 1) throw Error("audio must have at least one channel (got " + std::to_string(channels) + ")");
  if (sample_rate < 1 || target_rate < 1)
    throw Error("sample rates must be positive (got " + std::to_string(sample_rate) + " and " +
                std::to_string(target_rate) + ")");
  if (interleaved.size() % size_t(channels) != 0)
    throw Error("interleaved audio of " + std::to_string(interleaved.size()) + " samples is not whole frames of " +
                std::to_string(channels) + " channels");
  std::vector<float> mono;
  downmix(interleaved, channels, mono);
  Audio audio;
  audio.sample_rate = target_rate;
  audio.samples.reserve(size_t(double(mono.size()) * target_rate / sample_rate) + 64);
  StreamingResampler(sample_rate, target_rate).push(mono, true, audio.samples);
  clamp_to_full_scale(audio.samples);
  return audio;
}

std::vector<std::int16_t> to_pcm16(std::span<const float> samples) {
  std::vector<std::int16_t> out(samples.size());
  std::transform(samples.begin(), samples.end(), out.begin(),
                 [](float s) { return std::int16_t(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767)); });
  return out;
}

}  // namespace vocalip
