#pragma once
// Audio input: any file libsndfile reads (WAV, FLAC, OGG, ...), any rate and channel count, converted to
// 16 kHz mono float samples for alignment.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace vocalip {

inline constexpr int kAlignSampleRate = 16000;

struct Audio {
  std::vector<float> samples;  // mono, in [-1, 1]
  int sample_rate = kAlignSampleRate;
  double duration() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0; }
};

// Reads an audio file and converts it to 16 kHz mono: channels are averaged, other rates resampled
// (libsamplerate, medium-quality sinc, flat to 7.2 kHz). Read and resampled block by block, so time and
// memory are linear in the length; 16 kHz input passes through unchanged. Throws Error with a one-line
// message naming the path for: missing file, not audio, empty, shorter than 0.1 s, silent (peak < 1e-4), and
// beyond the limits of core/input_limits.h (checked on the header before decoding, and on the length while
// decoding): longer than 4 hours, a sample rate outside 1-768 kHz, more than 32 GB of declared samples.
Audio load_audio(const std::filesystem::path& path);

// Whether every sample lies below -80 dBFS (digital silence or dither; true for no samples): load_audio refuses such a
// file, and the voice-only phones of such samples are one pause.
bool is_silent(const Audio& audio);

// Downmixes interleaved samples (channels >= 1) to mono and resamples to target_rate (libsamplerate).
// Throws Error for channels < 1, rates < 1, or a sample count that is not whole frames.
Audio to_mono_resampled(const std::vector<float>& interleaved, int channels, int sample_rate,
                        int target_rate = kAlignSampleRate);

// Samples in [-1, 1] as 16-bit PCM, what PocketSphinx's front end and the live stream take: clamped, then rounded.
std::vector<std::int16_t> to_pcm16(std::span<const float> samples);

}  // namespace vocalip
