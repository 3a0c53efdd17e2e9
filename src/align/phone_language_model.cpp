#include "align/phone_language_model.h"

#include <unistd.h>

#include <string>

#include "core/embedded_data.h"
#include "core/error.h"

namespace vocalip {

PhoneLanguageModel::PhoneLanguageModel(Language language, const std::filesystem::path& acoustic_model_dir) {
  if (language == Language::English) {
    // PocketSphinx's phone recognition tutorial's language weight; the insertion penalty is its default.
    file_ = acoustic_model_dir.parent_path() / "en-us-phone.lm.bin";
    language_weight_ = "2.0", insertion_penalty_ = "0.65";
    if (!std::filesystem::exists(file_))
      throw Error("phone recognition needs the phone language model " + file_.string() +
                  "; install pocketsphinx-en-us or set VOCALIP_POCKETSPHINX_MODEL");
    return;
  }
  // Measured on the 18 utterances of ja-speech with a first phone model, each vowel one English phone
  // (bench/japanese_voice_only.cpp; dominant vowel agreement with the transcript's lips, weights r): language
  // weight 1: 38.7 %, 0.302; 2: 40.5 %, 0.333; 4: 16.8 %, 0.070 (at the tutorial's beams of 1e-20 the search
  // collapses to a few phones a recording; with beams of 1e-60 it does not, but weights of 3, 4, 6, 8 are no
  // better: 38.9, 39.2, 40.4, 37.8 %). The insertion penalty changes little (0.1: 38.4 %, 0.322; 0.01: 39.6 %,
  // 0.332). With the model as it is, 1.5 is about the same as 2 and 3 worse (vowels, r, mouth closed at m/b/p:
  // 43.9 %, 0.366, 50.7 %; 40.5 %, 0.351, 47.8 %; against 42.8 %, 0.359, 55.2 %). So English's settings are
  // Japanese's too.
  language_weight_ = "2.0", insertion_penalty_ = "0.65";
  const auto text = embedded_file("phones/ja_phones.arpa");
  if (!text) throw Error("internal: data file phones/ja_phones.arpa was not embedded; rebuild vocalip");
  std::string name = (std::filesystem::temp_directory_path() / "vocalip-ja-phones-XXXXXX.arpa").string();
  const int fd = mkstemps(name.data(), 5);
  if (fd < 0)
    throw Error("cannot write the Japanese phone model to a temporary file in " +
                std::filesystem::temp_directory_path().string());
  file_ = name, temporary_ = true;
  size_t written = 0;
  while (written < text->size()) {
    const ssize_t n = ::write(fd, text->data() + written, text->size() - written);
    if (n <= 0) break;
    written += size_t(n);
  }
  ::close(fd);
  if (written < text->size()) {
    std::filesystem::remove(file_);
    throw Error("cannot write the Japanese phone model to " + file_.string() + " (disk full?)");
  }
}

PhoneLanguageModel::~PhoneLanguageModel() {
  std::error_code ignored;
  if (temporary_) std::filesystem::remove(file_, ignored);
}

}  // namespace vocalip
