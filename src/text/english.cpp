#include "text/english.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <utility>

#include "core/error.h"
#include "core/espeak.h"
#include "core/input_limits.h"
#include "core/mapped_file.h"
#include "phones/phone_set.h"
#include "text/english_normaliser.h"
#include "text/espeak_to_arpabet.h"

namespace vocalip {

namespace {

constexpr std::string_view kEspeakVoice = "en-us";  // the accent of the CMU dictionary

constexpr uint8_t kNoPhone = 0xFF;  // in the phone-code table: not an English phone

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

Error unreadable(const std::filesystem::path& path) {
  return Error("cannot read the pronunciation dictionary " + path.string() +
               "; install pocketsphinx-en-us or give a CMU-format dictionary");
}

Error without_entries(const std::filesystem::path& path) {
  return Error("the pronunciation dictionary " + path.string() + " has no entries; give a CMU-format dictionary");
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw unreadable(path);
  std::string contents(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(contents.data(), static_cast<std::streamsize>(contents.size()));
  return contents;
}

// ARPAbet phones are one or two letters, so a phone's name packs into a 16-bit code: a table indexed by it
// turns a dictionary phone into its index in the phone set without hashing (135k entries load in one pass).
uint16_t phone_code(std::string_view name) {
  return name.size() == 1 ? uint8_t(name[0]) : uint16_t(uint8_t(name[0]) << 8 | uint8_t(name[1]));
}

// "OW1" -> "OW": cmudict's stress digits carry nothing the lips show.
std::string_view without_stress(std::string_view phone) {
  while (!phone.empty() && phone.back() >= '0' && phone.back() <= '9') phone.remove_suffix(1);
  return phone;
}

// The pronunciation of a word with a possessive or contracted "'s" from its base's: "john's" ends in Z,
// "pat's" in S, "alice's" in IH Z (the voicing and sibilance of the base's last phone decide).
std::vector<std::string> with_apostrophe_s(std::vector<std::string> base) {
  static const std::array<std::string_view, 6> sibilants = {"S", "Z", "SH", "ZH", "CH", "JH"};
  static const std::array<std::string_view, 5> voiceless = {"P", "T", "K", "F", "TH"};
  const std::string& last = base.back();
  if (std::find(sibilants.begin(), sibilants.end(), last) != sibilants.end()) {
    base.emplace_back("IH");
    base.emplace_back("Z");
  } else {
    bool is_voiceless = std::find(voiceless.begin(), voiceless.end(), last) != voiceless.end();
    base.emplace_back(is_voiceless ? "S" : "Z");
  }
  return base;
}

// Word -> pronunciation: a sorted array of string_views into the dictionary text, searched by bisection.
// cmudict is already in byte order, so loading it appends sequentially (no hashing, no allocation per
// entry; hash-table inserts into 135k nodes took three times as long, all cache misses).
class PronunciationIndex {
 public:
  struct PhoneRange {
    uint32_t begin = 0;  // into the phone pool
    uint32_t size = 0;
  };

  void reserve(size_t entries) { entries_.reserve(entries); }
  size_t size() const { return entries_.size(); }

  // Words may come in any order; a word's first pronunciation wins over later ones.
  void add(std::string_view word, PhoneRange range) {
    if (!entries_.empty() && word <= entries_.back().word) {
      if (word == entries_.back().word) return;
      sorted_ = false;
    }
    entries_.push_back({word, range});
  }

  // Call once all words are added.
  void finish() {
    if (sorted_) return;
    std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.word < b.word; });
    auto same_word = [](const Entry& a, const Entry& b) { return a.word == b.word; };
    entries_.erase(std::unique(entries_.begin(), entries_.end(), same_word), entries_.end());
    sorted_ = true;
  }

  const PhoneRange* find(std::string_view word) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), word,
                               [](const Entry& entry, std::string_view key) { return entry.word < key; });
    return it != entries_.end() && it->word == word ? &it->range : nullptr;
  }

 private:
  struct Entry {
    std::string_view word;
    PhoneRange range;
  };
  std::vector<Entry> entries_;
  bool sorted_ = true;
};

// The default dictionary, searched where it lies instead of parsed: pocketsphinx's cmudict lists its words in byte
// order, each word's variants "word(2)" after it, so bisecting the lines of the mapped file finds a word in 17
// steps. A run reads only the pages it looks at, instead of parsing all 135k lines (20 ms, 7 MB) for the few words
// of a transcript. The variants are out of order ("one(2)" before "one's") and are stepped over. english_test
// checks that every word is answered as the parsed dictionary answers it.
class MappedDictionary {
 public:
  explicit MappedDictionary(const std::filesystem::path& path) {
    auto file = MappedFile::open(path);
    if (!file) throw unreadable(path);
    if (file->bytes().empty()) throw without_entries(path);
    // Bisection touches a page here and there: reading ahead around each would map most of the file.
    file->expect_random_reads();
    file_ = std::move(file);
    text_ = file_->bytes();
  }

  // The word's line (its first pronunciation), or empty if the dictionary lacks it.
  std::string_view line_of(std::string_view word) const {
    size_t low = 0, high = text_.size();  // the lines that start in [low, high) may hold the word; low starts one
    while (low < high) {
      const size_t middle = low + (high - low) / 2;
      const size_t start = middle == 0 ? 0 : text_.rfind('\n', middle - 1) + 1;  // npos + 1 is 0
      size_t line = start;
      while (line < high && !is_word_line(line)) line = next_line(line);
      if (line >= high) {
        high = start;  // only variants from start on
        continue;
      }
      const int order = compare_key(line, word);
      if (order == 0) return text_.substr(line, next_line(line) - line);
      if (order < 0)
        low = next_line(line);
      else
        high = line;
    }
    return {};
  }

  int line_number(std::string_view line) const { return 1 + int(std::count(text_.data(), line.data(), '\n')); }

 private:
  size_t next_line(size_t line) const {
    const size_t end = text_.find('\n', line);
    return end == std::string_view::npos ? text_.size() : end + 1;
  }
  size_t key_end(size_t line) const {
    size_t end = line;
    while (end < text_.size() && !is_space(text_[end]) && text_[end] != '\n') ++end;
    return end;
  }
  // A line with a word's first pronunciation: not a variant, comment or empty line.
  bool is_word_line(size_t line) const {
    const size_t end = key_end(line);
    return end > line && text_[end - 1] != ')' && text_.compare(line, 3, ";;;") != 0;
  }
  // The line's word, in lower case as the parsed dictionary keeps it, against `word`.
  int compare_key(size_t line, std::string_view word) const {
    const size_t end = key_end(line);
    for (size_t k = 0; line + k < end; ++k) {
      if (k == word.size()) return 1;
      char c = text_[line + k];
      if (c >= 'A' && c <= 'Z') c += 'a' - 'A';
      if (c != word[k]) return (unsigned char)c < (unsigned char)word[k] ? -1 : 1;
    }
    return end - line == word.size() ? 0 : -1;
  }

  std::optional<MappedFile> file_;
  std::string_view text_;
};

}  // namespace

struct EnglishFrontEnd::Impl {
  using PhoneRange = PronunciationIndex::PhoneRange;

  // Pronunciations come from either the parsed dictionary (any CMU-format file) or the mapped default one.
  std::string dictionary_text;  // the file as read; the index keys point into it
  PronunciationIndex pronunciations;
  std::vector<uint8_t> phone_pool;  // every pronunciation's phones, as indices into phone_names
  std::unique_ptr<MappedDictionary> mapped;
  std::filesystem::path path;

  std::array<uint8_t, 65536> phone_index;  // by phone_code
  std::vector<std::string> phone_names;
  EnglishNormaliser normaliser;

  Impl();
  void load(const std::filesystem::path& path);
  void add_entry(std::string_view line, int line_number);
  // The phones of the pronunciation that follows a line's word, appended to `out`; throws Error naming the line
  // for a phone outside the English phone set.
  template <typename LineNumber>
  void append_phones(std::string_view pronunciation, const LineNumber& line_number, std::vector<uint8_t>& out) const;
  std::optional<std::vector<std::string>> dictionary_phones(std::string_view word) const;
  bool knows(std::string_view word) const;
  std::vector<std::string> pronounce(const SpokenWord& word) const;
};

EnglishFrontEnd::Impl::Impl() {
  phone_index.fill(kNoPhone);
  for (const PhoneInfo& phone : phone_set(Language::English).phones()) {
    if (phone.name == kPause) continue;
    phone_index[phone_code(phone.name)] = uint8_t(phone_names.size());
    phone_names.push_back(phone.name);
  }
}

void EnglishFrontEnd::Impl::load(const std::filesystem::path& dictionary) {
  path = dictionary;
  dictionary_text = read_whole_file(path);
  pronunciations.reserve(dictionary_text.size() / 24);  // cmudict lines average 24 bytes
  phone_pool.reserve(dictionary_text.size() / 3);
  std::string_view text = dictionary_text;
  int line_number = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    add_entry(text.substr(pos, end - pos), ++line_number);
    pos = end + 1;
  }
  pronunciations.finish();
  if (pronunciations.size() == 0) throw without_entries(path);
}

// One line "word PH PH ..." or "word(2) PH PH ...". Only a word's first pronunciation is kept: the numbered
// variants are alternatives, and the first is the common one.
void EnglishFrontEnd::Impl::add_entry(std::string_view line, int line_number) {
  if (line.empty() || line.starts_with(";;;")) return;
  size_t word_end = 0;
  while (word_end < line.size() && !is_space(line[word_end])) ++word_end;
  if (word_end == 0) return;
  // Keys point into dictionary_text; cmudict-0.7b writes words in capitals, so fold them in place.
  char* word_chars = dictionary_text.data() + (line.data() - dictionary_text.data());
  for (size_t k = 0; k < word_end; ++k)
    if (word_chars[k] >= 'A' && word_chars[k] <= 'Z') word_chars[k] += 'a' - 'A';
  std::string_view word = line.substr(0, word_end);
  if (word.ends_with(')')) return;  // "word(2)": a later variant

  PhoneRange range{uint32_t(phone_pool.size()), 0};
  const auto this_line = [line_number] { return line_number; };
  append_phones(line.substr(word_end), this_line, phone_pool);
  range.size = uint32_t(phone_pool.size() - range.begin);
  if (range.size > 0) pronunciations.add(word, range);
}

template <typename LineNumber>
void EnglishFrontEnd::Impl::append_phones(std::string_view pronunciation, const LineNumber& line_number,
                                          std::vector<uint8_t>& out) const {
  for (size_t pos = 0; pos < pronunciation.size();) {
    while (pos < pronunciation.size() && is_space(pronunciation[pos])) ++pos;
    size_t start = pos;
    while (pos < pronunciation.size() && !is_space(pronunciation[pos])) ++pos;
    if (pos == start) break;
    std::string_view phone = without_stress(pronunciation.substr(start, pos - start));
    uint8_t index = phone.size() == 1 || phone.size() == 2 ? phone_index[phone_code(phone)] : kNoPhone;
    if (index == kNoPhone)
      throw Error(path.string() + " line " + std::to_string(line_number()) + ": '" + std::string(phone) +
                  "' is not an English phone (data/phones/en.tsv); give a CMU-format ARPAbet dictionary");
    out.push_back(index);
  }
}

std::optional<std::vector<std::string>> EnglishFrontEnd::Impl::dictionary_phones(std::string_view word) const {
  std::vector<uint8_t> indices;
  if (mapped) {
    std::string_view line = mapped->line_of(word);
    if (line.empty()) return std::nullopt;
    if (line.ends_with('\n')) line.remove_suffix(1);
    const auto this_line = [&] { return mapped->line_number(line); };  // counted only for an error
    append_phones(line.substr(word.size()), this_line, indices);
  } else {
    const PhoneRange* range = pronunciations.find(word);
    if (range == nullptr) return std::nullopt;
    indices.assign(phone_pool.begin() + range->begin, phone_pool.begin() + range->begin + range->size);
  }
  if (indices.empty()) return std::nullopt;
  std::vector<std::string> phones;
  phones.reserve(indices.size());
  for (uint8_t index : indices) phones.push_back(phone_names[index]);
  return phones;
}

bool EnglishFrontEnd::Impl::knows(std::string_view word) const {
  if (!mapped) return pronunciations.find(word) != nullptr;
  return dictionary_phones(word).has_value();
}

std::vector<std::string> EnglishFrontEnd::Impl::pronounce(const SpokenWord& word) const {
  if (auto phones = dictionary_phones(word.text)) return std::move(*phones);
  if (word.text.ends_with("'s")) {
    if (auto base = dictionary_phones(std::string_view(word.text).substr(0, word.text.size() - 2)))
      return with_apostrophe_s(std::move(*base));
  }
  // Names, coinages, foreign words: espeak-ng's letter-to-sound rules, from the spelling as written so that
  // capitals ("NATO", "XYZ") read as it would read them.
  return espeak_word_to_arpabet(espeak::text_to_phonemes(word.spelling, kEspeakVoice));
}

EnglishFrontEnd::EnglishFrontEnd() : impl_(std::make_unique<Impl>()) {
  impl_->path = default_dictionary();
  impl_->mapped = std::make_unique<MappedDictionary>(impl_->path);
}

EnglishFrontEnd::EnglishFrontEnd(const std::filesystem::path& dictionary) : impl_(std::make_unique<Impl>()) {
  impl_->load(dictionary);
}

EnglishFrontEnd::~EnglishFrontEnd() = default;
EnglishFrontEnd::EnglishFrontEnd(EnglishFrontEnd&&) noexcept = default;
EnglishFrontEnd& EnglishFrontEnd::operator=(EnglishFrontEnd&&) noexcept = default;

std::filesystem::path EnglishFrontEnd::default_dictionary() {
  return std::filesystem::path(VOCALIP_POCKETSPHINX_MODEL_DIR) / "cmudict-en-us.dict";
}

std::vector<std::string> EnglishFrontEnd::normalise(std::string_view text) const {
  auto is_known = [this](std::string_view word) { return impl_->knows(word); };
  std::vector<std::string> words;
  for (auto& word : impl_->normaliser.normalise(text, is_known)) words.push_back(std::move(word.text));
  return words;
}

std::optional<std::vector<std::string>> EnglishFrontEnd::dictionary_pronunciation(std::string_view word) const {
  return impl_->dictionary_phones(word);
}

Transcript EnglishFrontEnd::read(std::string_view text) const {
  limits::check_transcript_bytes(text);
  auto is_known = [this](std::string_view word) { return impl_->knows(word); };
  Transcript transcript{Language::English, {}};
  const std::vector<SpokenWord> words = impl_->normaliser.normalise(text, is_known);
  limits::check_transcript_words(words.size());
  for (const SpokenWord& word : words) {
    auto phones = impl_->pronounce(word);
    if (!phones.empty()) transcript.words.push_back({word.text, std::move(phones)});  // unsayable: dropped
  }
  if (transcript.words.empty())
    throw Error("the text has no English words to speak; give a transcript with at least one word");
  return transcript;
}

}  // namespace vocalip
