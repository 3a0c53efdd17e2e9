#pragma once
// Open JTalk (Debian open-jtalk) run as a program: it reads Japanese text with the same MeCab
// dictionary as our front end and speaks it with an HTS voice (hts-voice-nitech-jp-atr503-m001).
//
// Its phone labels come from the trace file (-ot, section "[Output label]"): HTS full-context labels
// whose times are the durations of the generated speech, in 100 ns units but always whole frames of the
// voice (240 samples at 48 kHz = 5 ms for nitech_jp_atr503_m001). They are exact for the wav it writes
// (-ow, 48 kHz 16-bit mono): the last label ends where the audio ends, and its pauses are silent there.
// Open JTalk writes long vowels as two vowels (キョー -> ky o o), calls a pause inside the text "pau"
// (here: sil) and marks devoiced vowels in upper case (です -> d e s U).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

struct OpenJTalkOptions {
  std::filesystem::path program;     // empty: open_jtalk on $PATH
  std::filesystem::path voice;       // empty: $VOCALIP_OPEN_JTALK_VOICE, else Debian's nitech_jp_atr503_m001
  std::filesystem::path dictionary;  // empty: the front end's (JapaneseFrontEnd::default_dictionary_dir())
  std::vector<std::string> arguments;  // more of Open JTalk's options, e.g. {"-r", "1.1", "-fm", "2", "-a", "0.58"}
};

// True if the program, the voice and the dictionary are all there.
bool open_jtalk_available(const OpenJTalkOptions& options = {});

// Open JTalk's phone sequence and durations for a text (no audio kept). Open JTalk reads one line of at
// most about 1000 bytes per run, so longer text and each line are run in pieces cut at punctuation,
// and the pieces' labels joined in order (the pauses between them merged). Throws Error if Open JTalk
// is missing or fails.
Timeline open_jtalk_phones(std::string_view text, const OpenJTalkOptions& options = {});

// Speech synthesised by Open JTalk with its exact phone labels: test material for alignment.
struct SynthesisedSpeech {
  std::filesystem::path wav;  // 16-bit mono PCM
  int sample_rate = 0;        // 48000 for the default voice
  Timeline labels;            // Open JTalk's phones (sil for pau), times in seconds from the wav's start
};

// Speaks one line of text (at most about 1000 bytes; throws Error if longer) into wav_path.
SynthesisedSpeech open_jtalk_speak(std::string_view text, const std::filesystem::path& wav_path,
                                   const OpenJTalkOptions& options = {});

}  // namespace vocalip
