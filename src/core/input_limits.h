#pragma once
// Limits on the size of every input vocalip reads. A hostile or mistaken input (a video handed over as a
// transcript, a header that declares 2^40 samples, a manifest of a billion lines) fails with a one-line Error
// before anything is allocated from it, so memory is bounded by these figures, never by what a file claims.
// Each is far above any real input of its kind; README "Input limits" lists them.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace vocalip::limits {

inline constexpr double kMediaSeconds = 4 * 3600.0;             // audio, and video for capture: 4 hours
inline constexpr uint64_t kAudioDeclaredBytes = 32ull << 30;    // header frames x channels x 4 bytes: 32 GB
inline constexpr int kAudioMinRate = 1000;                      // Hz; below, no speech to align
inline constexpr int kAudioMaxRate = 768000;                    // Hz; the highest rate audio is sold in
inline constexpr size_t kTranscriptBytes = size_t(1) << 20;     // 1 MB of text
inline constexpr size_t kTranscriptWords = 100000;              // ~11 hours of speech at 150 words a minute
inline constexpr size_t kLabelFileBytes = size_t(64) << 20;     // 64 MB
inline constexpr size_t kLipTrackBytes = size_t(256) << 20;     // 256 MB (4 h at 60 fps in JSON is ~60 MB)
inline constexpr size_t kModelFileBytes = size_t(256) << 20;    // 256 MB (the default model is 0.6 MB)
inline constexpr size_t kManifestBytes = size_t(256) << 20;     // 256 MB
inline constexpr size_t kManifestLines = 1000000;
inline constexpr size_t kManifestLineBytes = size_t(64) << 10;  // 64 kB, text given inline included
inline constexpr int kVideoSide = 8192;                         // pixels, width and height

// Throw Error for a transcript longer than kTranscriptBytes, or of more than kTranscriptWords words: the
// front ends check both before the work that grows with them.
void check_transcript_bytes(std::string_view text);
void check_transcript_words(size_t words);

// "64 MB", "1 kB", "512 bytes": for messages.
std::string size_text(uint64_t bytes);

// The whole file, read in blocks so that a file (or pipe) longer than max_bytes is refused once that much
// has been read, whatever its size claims. what names the kind ("label file") in the one-line Errors: the
// file cannot be opened, or is larger than max_bytes.
std::string read_limited_file(const std::filesystem::path& path, size_t max_bytes, std::string_view what);

}  // namespace vocalip::limits
