#pragma once
// The phone language model that phone recognition (streaming_recogniser.h) searches with, per language, as
// PocketSphinx reads it: from a file. English: the en-us phone model of pocketsphinx-en-us. Japanese: Japanese
// phonotactics over the English acoustic phones that align Japanese (data/phones/ja_phones.arpa, derived by
// scripts/derive_ja_phone_lm.py), embedded in vocalip and written to a temporary file while the recogniser loads.
#include <filesystem>

#include "core/timeline.h"

namespace vocalip {

class PhoneLanguageModel {
 public:
  // acoustic_model_dir: the acoustic model's folder (the English model lies beside it). Throws Error if the
  // model file is missing or the temporary file cannot be written.
  PhoneLanguageModel(Language language, const std::filesystem::path& acoustic_model_dir);
  ~PhoneLanguageModel();  // removes the temporary file, if any
  PhoneLanguageModel(const PhoneLanguageModel&) = delete;
  PhoneLanguageModel& operator=(const PhoneLanguageModel&) = delete;

  const std::filesystem::path& file() const { return file_; }
  // PocketSphinx's -lw and -wip (the phones are the model's words): chosen per language, see the .cpp.
  const char* language_weight() const { return language_weight_; }
  const char* insertion_penalty() const { return insertion_penalty_; }

 private:
  std::filesystem::path file_;
  bool temporary_ = false;
  const char* language_weight_;
  const char* insertion_penalty_;
};

}  // namespace vocalip
