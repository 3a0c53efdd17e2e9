#pragma once
// The one door to espeak-ng. The library keeps process-global state and is not thread-safe, so it is
// initialised once (on first use, without an audio device) and every call below holds one lock.
// Throws Error if espeak-ng's data or the voice cannot be loaded.
#include <string>
#include <string_view>
#include <vector>

namespace vocalip::espeak {

// espeak-ng's own phoneme mnemonics (for example "h", "@", "oU"), stress marks removed. Mnemonics that start
// with '_' are pauses.
bool is_pause(std::string_view mnemonic);

// The phonemes of the text as the voice would read it, in order (pauses left out).
std::vector<std::string> text_to_phonemes(std::string_view text, std::string_view voice);

// The text as espeak-ng may read it: Latin script, digits, punctuation and symbols. Each control character,
// byte that is not part of valid UTF-8 (same length, so text positions in espeak's events still match) and
// letter of another script (one space for the whole character) becomes a space. Letters of other scripts
// make espeak-ng switch to another language's translator, and espeak-ng 1.51 then reads freed memory for a
// character that language cannot name (fuzz/findings/english_espeak_heap_use_after_free: a lone U+11F8, an
// old Hangul final consonant); the English voice cannot read them as English anyway.
std::string readable_text(std::string_view text);

struct PhonemeEvent {
  std::string mnemonic;
  double start = 0;       // seconds from the start of the speech
  int text_position = 0;  // 1-based character position of the word the phoneme belongs to
};

struct Speech {
  std::vector<PhonemeEvent> phonemes;  // in time order; each lasts until the next one starts
  double end = 0;                      // seconds: when the last phoneme ends
};

// Synthesises the text (the audio is discarded) and reports when each phoneme starts.
Speech speak(std::string_view text, std::string_view voice);

}  // namespace vocalip::espeak
