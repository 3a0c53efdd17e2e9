#include "core/espeak.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "core/error.h"
#include "core/shared_library.h"

namespace vocalip::espeak {

namespace {

// Separates phoneme names in espeak_TextToPhonemes output; a control character, so it can never be part of a
// mnemonic (pause names such as "_:" already use '_').
constexpr char kPhonemeSeparator = '\x1f';

class Library {
 public:
  static Library& instance() {
    static Library library;
    return library;
  }

  // Locks the library for one call and selects the voice; throws Error if espeak-ng is unusable.
  std::unique_lock<std::mutex> use(std::string_view voice) {
    std::unique_lock lock(mutex_);
    if (!loaded_)
      throw Error(std::string("cannot load espeak-ng's library ") + VOCALIP_ESPEAK_SONAME + "; install libespeak-ng1");
    if (sample_rate_ <= 0) throw Error("espeak-ng could not load its data; install espeak-ng-data or set ESPEAK_DATA_PATH");
    if (voice != voice_) {
      if (set_voice_by_name(std::string(voice).c_str()) != EE_OK)
        throw Error("espeak-ng has no voice '" + std::string(voice) + "'; install espeak-ng-data");
      voice_ = voice;
    }
    return lock;
  }

  // espeak-ng's functions; call them only while holding the lock of use().
  decltype(&espeak_SetVoiceByName) set_voice_by_name = nullptr;
  decltype(&espeak_TextToPhonemes) text_to_phonemes = nullptr;
  decltype(&espeak_Synth) synth = nullptr;

 private:
  // espeak-ng is opened on first use, not linked: its audio output brings about 25 shared libraries (PulseAudio,
  // ALSA, X11, systemd) into every run, and most runs never read a word that the dictionary lacks. It is never
  // closed: espeak-ng keeps global state until the process exits.
  Library() {
    const SharedLibrary library(VOCALIP_ESPEAK_SONAME);
    auto symbol = [&library](auto& function, const char* name) { return library.bind(function, name); };
    decltype(&espeak_Initialize) initialize = nullptr;
    decltype(&espeak_SetSynthCallback) set_synth_callback = nullptr;
    loaded_ = symbol(initialize, "espeak_Initialize") && symbol(set_synth_callback, "espeak_SetSynthCallback") &&
              symbol(set_voice_by_name, "espeak_SetVoiceByName") && symbol(text_to_phonemes, "espeak_TextToPhonemes") &&
              symbol(synth, "espeak_Synth");
    if (!loaded_) return;
    const char* data_dir = VOCALIP_ESPEAK_DATA_DIR[0] ? VOCALIP_ESPEAK_DATA_DIR : nullptr;
    // The legacy espeak_Initialize is the only entry point that can switch phoneme events on; with
    // AUDIO_OUTPUT_SYNCHRONOUS it opens no audio device and espeak_Synth returns when synthesis is done.
    sample_rate_ =
        initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, data_dir, espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    if (sample_rate_ > 0) set_synth_callback(&Library::on_synthesis);
  }

  static int on_synthesis(short*, int, espeak_EVENT* events) {
    for (espeak_EVENT* event = events; event->type != espeakEVENT_LIST_TERMINATED; ++event) {
      auto* speech = static_cast<Speech*>(event->user_data);
      if (speech == nullptr) continue;
      double time = event->audio_position / 1000.0;
      speech->end = std::max(speech->end, time);
      if (event->type == espeakEVENT_PHONEME) {
        std::string mnemonic(event->id.string, strnlen(event->id.string, sizeof event->id.string));
        speech->phonemes.push_back({std::move(mnemonic), time, event->text_position});
      }
    }
    return 0;  // keep synthesising
  }

  bool loaded_ = false;
  std::mutex mutex_;
  int sample_rate_ = 0;
  std::string voice_;
};

// Latin letters (with their IPA and modifier letters and combining accents), Latin Extended Additional,
// and the symbol blocks from General Punctuation to Miscellaneous Symbols and Arrows (no letters of any
// script): what the English voice reads without switching language.
bool is_english_readable(char32_t code) {
  return code < 0x370 || (code >= 0x1E00 && code <= 0x1EFF) || (code >= 0x2000 && code <= 0x2BFF);
}

bool is_stress_mark(char c) { return c == '\'' || c == ',' || c == '%' || c == '='; }

// Splits espeak_TextToPhonemes output (words separated by spaces, phonemes by kPhonemeSeparator).
void append_mnemonics(std::string_view output, std::vector<std::string>& mnemonics) {
  std::string current;
  auto flush = [&] {
    if (!current.empty() && !is_pause(current)) mnemonics.push_back(current);
    current.clear();
  };
  for (char c : output) {
    if (c == kPhonemeSeparator || c == ' ' || c == '\n')
      flush();
    else if (!is_stress_mark(c))
      current += c;
  }
  flush();
}

}  // namespace

bool is_pause(std::string_view mnemonic) { return !mnemonic.empty() && mnemonic.front() == '_'; }

std::string readable_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char lead = text[i];
    const size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    char32_t code = length == 1 ? lead : length == 2 ? lead & 0x1F : length == 3 ? lead & 0x0F : lead & 0x07;
    for (size_t k = 1; valid && k < length; ++k) {
      const unsigned char next = text[i + k];
      valid = (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond Unicode are as invalid as stray bytes.
    static constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    valid = valid && code >= kSmallest[length] && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    const bool control = code < 0x20 || (code >= 0x7F && code <= 0x9F);
    if (valid && !control && is_english_readable(code))
      out.append(text.substr(i, length));
    else
      out.push_back(' ');
    i += valid ? length : 1;
  }
  return out;
}

std::vector<std::string> text_to_phonemes(std::string_view text, std::string_view voice) {
  std::string terminated = readable_text(text);
  Library& library = Library::instance();
  auto lock = library.use(voice);
  std::vector<std::string> mnemonics;
  // espeak_TextToPhonemes translates one clause per call and advances the pointer; null at the end.
  const void* position = terminated.c_str();
  const int phoneme_mode = espeakPHONEMES_SHOW | (kPhonemeSeparator << 8);
  while (position != nullptr) {
    const char* output = library.text_to_phonemes(&position, espeakCHARS_UTF8, phoneme_mode);
    if (output != nullptr) append_mnemonics(output, mnemonics);
  }
  return mnemonics;
}

Speech speak(std::string_view text, std::string_view voice) {
  std::string terminated = readable_text(text);
  Library& library = Library::instance();
  auto lock = library.use(voice);
  Speech speech;
  espeak_ERROR result =
      library.synth(terminated.c_str(), terminated.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, &speech);
  if (result != EE_OK) throw Error("espeak-ng failed to speak the text; check that espeak-ng-data is installed");
  if (!speech.phonemes.empty()) speech.end = std::max(speech.end, speech.phonemes.back().start);
  return speech;
}

}  // namespace vocalip::espeak
