#include "text/japanese.h"

#include <mecab.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "core/shared_library.h"
#include "core/tsv.h"

namespace vocalip {
namespace {

// ---- UTF-8 ------------------------------------------------------------------------------------------

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  for (size_t i = 0; i < text.size();) {
    unsigned char lead = text[i];
    size_t length = lead < 0x80 ? 1 : (lead >> 5) == 6 ? 2 : (lead >> 4) == 14 ? 3 : (lead >> 3) == 30 ? 4 : 0;
    if (length == 0 || i + length > text.size()) {  // a stray byte: keep going, as U+FFFD
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    char32_t code = length == 1 ? lead : lead & (0x7F >> length);
    for (size_t k = 1; k < length; ++k) code = (code << 6) | (text[i + k] & 0x3F);
    out.push_back(code);
    i += length;
  }
  return out;
}

std::string encode_utf8(std::u32string_view text) {
  std::string out;
  for (char32_t c : text) {
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xC0 | (c >> 6));
      out += char(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += char(0xE0 | (c >> 12));
      out += char(0x80 | ((c >> 6) & 0x3F));
      out += char(0x80 | (c & 0x3F));
    } else {
      out += char(0xF0 | (c >> 18));
      out += char(0x80 | ((c >> 12) & 0x3F));
      out += char(0x80 | ((c >> 6) & 0x3F));
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

constexpr char32_t kLongVowelMark = U'ー';
constexpr char32_t kDevoicingMark = U'’';  // Open JTalk's dictionary writes it after a devoiced mora (デス’)

bool is_hiragana(char32_t c) { return c >= U'ぁ' && c <= U'ゖ'; }
bool is_katakana(char32_t c) { return (c >= U'ァ' && c <= U'ヺ') || c == kLongVowelMark; }
bool is_kana(char32_t c) { return is_hiragana(c) || is_katakana(c); }
// ASCII and full-width digits.
std::optional<int> digit_value(char32_t c) {
  if (c >= U'0' && c <= U'9') return int(c - U'0');
  if (c >= U'０' && c <= U'９') return int(c - U'０');
  return std::nullopt;
}
// ASCII and full-width latin letters, as upper-case ASCII.
std::optional<char32_t> latin_letter(char32_t c) {
  if (c >= U'a' && c <= U'z') return c - U'a' + U'A';
  if (c >= U'A' && c <= U'Z') return c;
  if (c >= U'ａ' && c <= U'ｚ') return c - U'ａ' + U'A';
  if (c >= U'Ａ' && c <= U'Ｚ') return c - U'Ａ' + U'A';
  return std::nullopt;
}
char32_t to_katakana(char32_t c) { return is_hiragana(c) ? c + (U'ア' - U'あ') : c; }

// ---- Data tables (data/text/*.tsv) --------------------------------------------------------------------

std::string_view data_file(std::string_view name) {
  auto text = embedded_file(name);
  if (!text) throw Error("internal: data file " + std::string(name) + " was not embedded; rebuild vocalip");
  return *text;
}

[[noreturn]] void bad_row(std::string_view file, const TsvRow& row, const std::string& what) {
  throw Error("internal: " + std::string(file) + " line " + std::to_string(row.line) + ": " + what);
}

struct KanaTable {
  std::map<std::u32string, std::vector<std::string>, std::less<>> phonemes;
  size_t longest_key = 1;
};

const KanaTable& kana_table() {
  static const KanaTable table = [] {
    constexpr std::string_view file = "text/kana_phonemes.tsv";
    KanaTable t;
    for (const auto& row : parse_tsv(data_file(file))) {
      if (row.fields.size() != 2) bad_row(file, row, "expected kana<TAB>phonemes");
      std::u32string kana = decode_utf8(row.fields[0]);
      t.longest_key = std::max(t.longest_key, kana.size());
      t.phonemes[kana] = split_words(row.fields[1]);
    }
    return t;
  }();
  return table;
}

struct NumberWords {
  std::map<int, std::string> digits;
  std::map<unsigned long long, std::string> places;  // 10, 100, 1000
  std::map<unsigned long long, std::string> groups;  // 10^4, 10^8, 10^12
  std::map<unsigned long long, std::string> sandhi;  // digit x place -> its changed sound
  std::string point;
};

const NumberWords& number_words() {
  static const NumberWords words = [] {
    constexpr std::string_view file = "text/ja_numbers.tsv";
    NumberWords w;
    for (const auto& row : parse_tsv(data_file(file))) {
      if (row.fields.size() != 3) bad_row(file, row, "expected kind<TAB>value<TAB>kana");
      const std::string& kind = row.fields[0];
      const std::string& kana = row.fields[2];
      if (kind == "point") {
        w.point = kana;
        continue;
      }
      unsigned long long value = std::stoull(row.fields[1]);
      if (kind == "digit") w.digits[int(value)] = kana;
      else if (kind == "place") w.places[value] = kana;
      else if (kind == "group") w.groups[value] = kana;
      else if (kind == "sandhi") w.sandhi[value] = kana;
      else bad_row(file, row, "unknown kind '" + kind + "'");
    }
    if (w.digits.size() != 10 || w.places.size() != 3 || w.point.empty()) throw Error("internal: " + std::string(file) + " is incomplete");
    return w;
  }();
  return words;
}

const std::map<char32_t, std::string>& latin_letter_readings() {
  static const auto letters = [] {
    constexpr std::string_view file = "text/latin_letters.tsv";
    std::map<char32_t, std::string> table;
    for (const auto& row : parse_tsv(data_file(file))) {
      std::u32string letter = decode_utf8(row.fields[0]);
      if (row.fields.size() != 2 || letter.size() != 1) bad_row(file, row, "expected letter<TAB>katakana");
      table[letter[0]] = row.fields[1];
    }
    return table;
  }();
  return letters;
}

const std::set<char32_t>& pause_marks() {
  static const auto marks = [] {
    constexpr std::string_view file = "text/ja_pause_marks.tsv";
    std::set<char32_t> set;
    for (const auto& row : parse_tsv(data_file(file))) {
      std::u32string mark = decode_utf8(row.fields[0]);
      if (mark.size() != 1) bad_row(file, row, "expected one character");
      set.insert(mark[0]);
    }
    return set;
  }();
  return marks;
}

// ---- Numbers ----------------------------------------------------------------------------------------

// One group of up to four digits (0..9999) in katakana: 1234 -> センニヒャクサンジューヨン.
std::string read_four_digits(int value) {
  const NumberWords& words = number_words();
  std::string out;
  for (unsigned long long place : {1000ull, 100ull, 10ull}) {
    int digit = int(value / place) % 10;
    if (digit == 0) continue;
    if (auto sound = words.sandhi.find(digit * place); sound != words.sandhi.end()) out += sound->second;
    else out += (digit == 1 ? "" : words.digits.at(digit)) + words.places.at(place);
  }
  if (value % 10) out += words.digits.at(value % 10);
  return out;
}

// A whole number of up to 16 digits in katakana, by groups of four (万, 億, 兆).
std::string read_integer(unsigned long long value) {
  const NumberWords& words = number_words();
  if (value == 0) return words.digits.at(0);
  std::string out;
  for (auto group = words.groups.rbegin(); group != words.groups.rend(); ++group) {
    int count = int(value / group->first % 10000);
    if (count == 0) continue;
    if (auto sound = words.sandhi.find(group->first); count == 1 && sound != words.sandhi.end()) out += sound->second;
    else out += read_four_digits(count) + group->second;
  }
  return out + read_four_digits(int(value % 10000));
}

// Digits (ASCII or full width, thousands commas allowed) with an optional decimal point, in katakana.
// Longer than 16 digits: read digit by digit, as people read codes.
std::string read_number(std::u32string_view number) {
  const NumberWords& words = number_words();
  std::string whole;
  std::string fraction;
  bool after_point = false;
  for (char32_t c : number) {
    if (auto digit = digit_value(c)) (after_point ? fraction : whole) += char('0' + *digit);
    else if (c == U'.' || c == U'．') after_point = true;
  }
  std::string out;
  if (whole.size() <= 16) {
    out = read_integer(std::stoull(whole.empty() ? "0" : whole));
  } else {
    for (char d : whole) out += words.digits.at(d - '0');
  }
  if (!fraction.empty()) {
    out += words.point;
    for (char d : fraction) out += words.digits.at(d - '0');
  }
  return out;
}

}  // namespace

// ---- Kana -> phonemes -------------------------------------------------------------------------------

namespace {
bool is_short_vowel(const std::string& phone) { return phone.size() == 1 && std::string_view("aiueoAIUEO").find(phone[0]) != std::string_view::npos; }
char lower(char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; }
char upper(char c) { return c >= 'a' && c <= 'z' ? char(c - 'a' + 'A') : c; }
}  // namespace

std::vector<std::string> kana_to_phonemes(std::string_view kana) {
  const KanaTable& table = kana_table();
  std::u32string text = decode_utf8(kana);
  std::transform(text.begin(), text.end(), text.begin(), to_katakana);
  std::vector<std::string> phones;
  for (size_t i = 0; i < text.size();) {
    char32_t c = text[i];
    if (c == kLongVowelMark || c == kDevoicingMark) {
      // Both change the vowel before them; with none (a word that starts with ー), they say nothing.
      if (!phones.empty() && is_short_vowel(phones.back())) {
        char vowel = phones.back()[0];
        phones.back() = c == kLongVowelMark ? std::string{lower(vowel), ':'} : std::string{upper(vowel)};
      }
      ++i;
      continue;
    }
    if (!is_kana(c)) throw Error("'" + encode_utf8(text.substr(i, 1)) + "' in '" + std::string(kana) + "' is not kana");
    size_t length = std::min(table.longest_key, text.size() - i);
    for (; length > 0; --length) {
      auto entry = table.phonemes.find(std::u32string_view(text).substr(i, length));
      if (entry == table.phonemes.end()) continue;
      phones.insert(phones.end(), entry->second.begin(), entry->second.end());
      break;
    }
    if (length == 0) throw Error("internal: no phonemes for kana '" + encode_utf8(text.substr(i, 1)) + "' in text/kana_phonemes.tsv");
    i += length;
  }
  return phones;
}

bool has_pause_mark(std::string_view text) {
  const auto& marks = pause_marks();
  std::u32string codes = decode_utf8(text);
  return std::any_of(codes.begin(), codes.end(), [&](char32_t c) { return marks.count(c) > 0; });
}

// ---- MeCab ------------------------------------------------------------------------------------------

namespace {

// The fields of a MeCab feature string (comma-separated).
std::vector<std::string> split_features(std::string_view feature) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    size_t comma = feature.find(',', start);
    fields.emplace_back(feature.substr(start, comma == std::string_view::npos ? feature.npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// Feature columns of Open JTalk's naist-jdic: part of speech (4), conjugation (2), base form, reading,
// pronunciation, accent, accent chain rule. Words the dictionary lacks have only the first 7.
constexpr size_t kPartOfSpeech = 0;
constexpr size_t kPronunciation = 8;
constexpr size_t kAccent = 9;  // "nucleus/morae": the mora (1-based) where the pitch falls, 0 for none

// What MeCab's dicrc must say for this dictionary; Debian's open-jtalk-mecab-naist-jdic ships none.
constexpr std::string_view kDicrc =
    "cost-factor = 800\n"
    "bos-feature = BOS/EOS,*,*,*,*,*,*,*,*\n"
    "eval-size = 8\n"
    "unk-eval-size = 4\n"
    "config-charset = UTF-8\n";

// MeCab 0.996 always reads <dicdir>/dicrc, whatever -r says, so the dictionary is given to it as a
// private folder of links to the dictionary's files beside our dicrc. The folder goes away as soon as
// the model is loaded (the dictionary stays mapped).
class PrivateDictionaryDir {
 public:
  explicit PrivateDictionaryDir(const std::filesystem::path& dictionary_dir) {
    std::error_code no_temp;
    std::filesystem::path temp = std::filesystem::temp_directory_path(no_temp);
    std::string pattern = (temp / "vocalip-mecab-XXXXXX").string();
    if (no_temp || !mkdtemp(pattern.data())) throw Error("cannot create a temporary folder (TMPDIR: '" + temp.string() + "'); set TMPDIR to a writable folder");
    path_ = pattern;
    std::error_code failed;
    for (const char* name : {"sys.dic", "unk.dic", "matrix.bin", "char.bin"})
      if (!failed) std::filesystem::create_symlink(std::filesystem::absolute(dictionary_dir / name), path_ / name, failed);
    std::ofstream rc(path_ / "dicrc");
    rc << kDicrc;
    if (failed || !rc.flush()) {
      std::filesystem::remove_all(path_, failed);
      throw Error("cannot prepare the MeCab dictionary in " + path_.parent_path().string() + "; check that TMPDIR is writable");
    }
  }
  ~PrivateDictionaryDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  PrivateDictionaryDir(const PrivateDictionaryDir&) = delete;
  PrivateDictionaryDir& operator=(const PrivateDictionaryDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// MeCab is opened on first use, not linked: only Japanese text needs it, and loading it cost every other run
// about 1.3 ms. Its C entry points are looked up; the C model is its C++ MeCab::Model (libmecab.cpp casts one to
// the other), whose virtual functions need no symbols. It is never closed.
struct Mecab {
  decltype(&mecab_model_new) model_new = nullptr;
  decltype(&mecab_strerror) error_text = nullptr;

  // Throws Error if MeCab cannot be loaded.
  static const Mecab& get() {
    static const Mecab library;
    if (!library.model_new || !library.error_text)
      throw Error(std::string("cannot load MeCab's library ") + VOCALIP_MECAB_SONAME + "; install libmecab2");
    return library;
  }
  std::string last_error() const { return error_text(nullptr); }

 private:
  Mecab() {
    const SharedLibrary library(VOCALIP_MECAB_SONAME);
    library.bind(model_new, "mecab_model_new");
    library.bind(error_text, "mecab_strerror");
  }
};

MeCab::Model* load_model(const std::filesystem::path& dictionary_dir) {
  for (const char* name : {"sys.dic", "unk.dic", "matrix.bin", "char.bin"})
    if (!std::filesystem::exists(dictionary_dir / name))
      throw Error("no MeCab dictionary in " + dictionary_dir.string() + " (" + name +
                  " missing); install open-jtalk-mecab-naist-jdic or set VOCALIP_MECAB_DIC");
  PrivateDictionaryDir dir(dictionary_dir);
  std::string dicdir = dir.path().string();
  std::string rcfile = (dir.path() / "dicrc").string();
  // argv form, so that a path with spaces stays one argument.
  std::vector<std::string> args = {"mecab", "-d", dicdir, "-r", rcfile};
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  const Mecab& mecab = Mecab::get();
  auto* model = reinterpret_cast<MeCab::Model*>(mecab.model_new(int(argv.size()), argv.data()));
  if (!model)
    throw Error("cannot load the MeCab dictionary in " + dictionary_dir.string() + " (" + mecab.last_error() +
                "); reinstall open-jtalk-mecab-naist-jdic");
  return model;
}

// One unit of the text as the front end sees it: a word with its katakana reading, a pause, a symbol
// that is not spoken (brackets, quotes), or text that has no reading (a kanji the dictionary lacks).
struct Token {
  enum class Kind { Word, Pause, Symbol, Unreadable };
  Kind kind = Kind::Word;
  std::string surface;
  std::string kana;
  int accent_nucleus = 0;     // from the dictionary; Open JTalk keeps that mora voiced
  bool keeps_voice = false;   // fillers are never devoiced
};

bool is_all_kana(std::string_view text) {
  std::u32string codes = decode_utf8(text);
  return !codes.empty() && std::all_of(codes.begin(), codes.end(), [](char32_t c) { return is_kana(c) || c == kDevoicingMark; });
}

// Reading of a surface the dictionary does not know: kana as written, digit runs as numbers, latin
// letters spelled; nullopt if any other character is in it.
std::optional<std::string> surface_reading(std::u32string_view surface) {
  std::string kana;
  for (size_t i = 0; i < surface.size();) {
    char32_t c = surface[i];
    if (is_kana(c)) {
      kana += encode_utf8(std::u32string(1, to_katakana(c)));
      ++i;
    } else if (digit_value(c)) {
      size_t end = i;
      while (end < surface.size() && (digit_value(surface[end]) || surface[end] == U'.' || surface[end] == U'．' ||
                                      surface[end] == U',' || surface[end] == U'，'))
        ++end;
      kana += read_number(surface.substr(i, end - i));
      i = end;
    } else if (auto letter = latin_letter(c)) {
      kana += latin_letter_readings().at(*letter);
      ++i;
    } else {
      return std::nullopt;
    }
  }
  return kana;
}

bool is_number_part(std::u32string_view surface) {
  return !surface.empty() && std::all_of(surface.begin(), surface.end(), [](char32_t c) {
           return digit_value(c) || c == U'.' || c == U'．' || c == U',' || c == U'，';
         });
}

Token token_from_node(const MeCab::Node& node) {
  Token token;
  token.surface = std::string(node.surface, node.length);
  std::u32string surface = decode_utf8(token.surface);
  std::vector<std::string> features = split_features(node.feature);
  bool known = node.stat != MECAB_UNK_NODE && features.size() > kPronunciation && features[kPronunciation] != "*";
  if (surface.size() == 1 && pause_marks().count(surface[0])) {
    token.kind = Token::Kind::Pause;
  } else if (known && is_all_kana(features[kPronunciation])) {  // symbols too: Ｋ reads ケイ
    token.kana = features[kPronunciation];
    token.accent_nucleus = features.size() > kAccent ? std::atoi(features[kAccent].c_str()) : 0;
    token.keeps_voice = features[kPartOfSpeech] == "フィラー";
  } else if (auto reading = surface_reading(surface); reading && !reading->empty()) {
    token.kana = *reading;
  } else if (known && features[kPartOfSpeech] == "記号") {
    token.kind = Token::Kind::Symbol;
  } else {
    token.kind = Token::Kind::Unreadable;
  }
  return token;
}

// MeCab splits full-width digits one by one (１２３ -> イチ ニ サン): runs of digits, and the commas and
// points between them, are joined back into one number before they are read.
std::vector<const MeCab::Node*> join_number_runs(const MeCab::Node* first, std::vector<std::string>& surfaces) {
  std::vector<const MeCab::Node*> nodes;
  for (const MeCab::Node* node = first; node; node = node->next) {
    if (node->stat == MECAB_BOS_NODE || node->stat == MECAB_EOS_NODE) continue;
    std::string surface(node->surface, node->length);
    bool touches_previous = node->rlength == node->length;  // no space before it
    // The run must start with a digit (".11" is a point, then 11): only then does surface_reading read it.
    if (!nodes.empty() && touches_previous && is_number_part(decode_utf8(surfaces.back())) &&
        digit_value(decode_utf8(surfaces.back()).front()) && is_number_part(decode_utf8(surface))) {
      surfaces.back() += surface;
      continue;
    }
    nodes.push_back(node);
    surfaces.push_back(surface);
  }
  return nodes;
}

}  // namespace

// ---- Front end --------------------------------------------------------------------------------------

struct JapaneseFrontEnd::Impl {
  std::unique_ptr<MeCab::Model> model;
  std::unique_ptr<MeCab::Tagger> tagger;  // Tagger::parse(Lattice*) is thread-safe; lattices are per call

  std::vector<Token> tokens(std::string_view text) const {
    std::unique_ptr<MeCab::Lattice> lattice(model->createLattice());
    std::string sentence(text);
    lattice->set_sentence(sentence.c_str(), sentence.size());
    if (!tagger->parse(lattice.get())) throw Error(std::string("MeCab could not analyse the text: ") + lattice->what());
    std::vector<std::string> surfaces;
    std::vector<const MeCab::Node*> nodes = join_number_runs(lattice->bos_node(), surfaces);
    std::vector<Token> result;
    for (size_t i = 0; i < nodes.size(); ++i) {
      std::u32string surface = decode_utf8(surfaces[i]);
      if (surfaces[i].size() != nodes[i]->length) {  // a joined number
        result.push_back({Token::Kind::Word, surfaces[i], *surface_reading(surface)});
      } else {
        result.push_back(token_from_node(*nodes[i]));
      }
    }
    return result;
  }
};

JapaneseFrontEnd::JapaneseFrontEnd(const std::filesystem::path& dictionary_dir) : impl_(std::make_unique<Impl>()) {
  impl_->model.reset(load_model(dictionary_dir));
  impl_->tagger.reset(impl_->model->createTagger());
  if (!impl_->tagger) throw Error("cannot start MeCab: " + Mecab::get().last_error());
}
JapaneseFrontEnd::~JapaneseFrontEnd() = default;
JapaneseFrontEnd::JapaneseFrontEnd(JapaneseFrontEnd&&) noexcept = default;
JapaneseFrontEnd& JapaneseFrontEnd::operator=(JapaneseFrontEnd&&) noexcept = default;

std::filesystem::path JapaneseFrontEnd::default_dictionary_dir() {
  const char* env = std::getenv("VOCALIP_MECAB_DIC");
  return env && *env ? env : VOCALIP_MECAB_DIC_DIR;
}

std::vector<std::string> JapaneseFrontEnd::readings(std::string_view text) const {
  std::vector<std::string> kana;
  for (const Token& token : impl_->tokens(text))
    if (token.kind == Token::Kind::Word) kana.push_back(token.kana);
  return kana;
}

namespace {

// A phone of the utterance as devoicing sees it: the phone, and whether Open JTalk keeps it voiced.
struct DevoicingPhone {
  std::string* phone;
  bool keeps_voice = false;
};

bool is_voiceless_consonant(std::string_view phone) {
  static const std::set<std::string, std::less<>> voiceless = {"k", "ky", "s", "sh", "t", "ty", "ch", "ts", "h", "hy", "f", "p", "py"};
  return voiceless.count(phone) > 0;
}

// Consonant pairs around an i or u that Open JTalk leaves voiced (a fricative before a like one).
bool is_voicing_exception(std::string_view before, std::string_view after) {
  static const std::set<std::pair<std::string_view, std::string_view>> pairs = {
      {"s", "s"}, {"s", "sh"}, {"f", "f"}, {"f", "h"}, {"f", "hy"}, {"h", "f"}, {"h", "h"}, {"h", "hy"}};
  return pairs.count({before, after}) > 0;
}

// Open JTalk's rule for vowels the dictionary does not mark: i and u between voiceless consonants lose
// their voice, except at the accent nucleus, in fillers, between like fricatives, and never two morae in
// a row. A stretch ends at a pause.
void devoice_between_voiceless(const std::vector<DevoicingPhone>& phones) {
  for (size_t i = 1; i + 1 < phones.size(); ++i) {
    std::string& vowel = *phones[i].phone;
    if ((vowel != "i" && vowel != "u") || phones[i].keeps_voice) continue;
    const std::string& before = *phones[i - 1].phone;
    const std::string& after = *phones[i + 1].phone;
    bool previous_mora_devoiced = i >= 2 && (*phones[i - 2].phone == "I" || *phones[i - 2].phone == "U");
    if (is_voiceless_consonant(before) && is_voiceless_consonant(after) && !is_voicing_exception(before, after) &&
        !previous_mora_devoiced)
      vowel[0] = upper(vowel[0]);
  }
}

// Words in order, each with its kana, and whether a pause (or dropped text) comes before it.
struct ReadWord {
  std::string surface;
  std::string kana;
  int accent_nucleus = 0;
  bool keeps_voice = false;
  bool after_break = false;
};

std::vector<ReadWord> words_of(const std::vector<Token>& tokens, std::vector<std::string>* notes) {
  std::vector<ReadWord> words;
  bool after_break = true;
  for (const Token& token : tokens) {
    if (token.kind == Token::Kind::Unreadable && notes) notes->push_back("dropped '" + token.surface + "': it has no Japanese reading");
    if (token.kind == Token::Kind::Symbol) continue;
    if (token.kind != Token::Kind::Word) {
      after_break = true;
      continue;
    }
    // MeCab often splits a long vowel off its word (きょー -> きょ + ー): it belongs to the word before.
    if (token.kana.starts_with("ー") && !words.empty() && !after_break) {
      words.back().surface += token.surface;
      words.back().kana += token.kana;
      continue;
    }
    words.push_back({token.surface, token.kana, token.accent_nucleus, token.keeps_voice, after_break});
    after_break = false;
  }
  return words;
}

// The word's phones for devoicing, with the vowel of the accent nucleus (counted in morae: every vowel,
// long vowels twice, N and cl) kept voiced.
void append_for_devoicing(std::vector<DevoicingPhone>& stretch, std::vector<std::string>& phones, const ReadWord& word) {
  int mora = 0;
  for (std::string& phone : phones) {
    bool vowel = is_short_vowel(phone) || phone.ends_with(":");
    bool at_nucleus = vowel && mora + 1 == word.accent_nucleus;
    stretch.push_back({&phone, word.keeps_voice || at_nucleus});
    if (vowel || phone == "N" || phone == "cl") mora += phone.ends_with(":") ? 2 : 1;
  }
}

}  // namespace

Transcript JapaneseFrontEnd::read(std::string_view text, std::vector<std::string>* notes) const {
  Transcript transcript;
  transcript.language = Language::Japanese;
  limits::check_transcript_bytes(text);
  std::vector<ReadWord> words = words_of(impl_->tokens(text), notes);
  limits::check_transcript_words(words.size());
  std::vector<ReadWord> read_words;
  for (ReadWord& word : words) {
    std::vector<std::string> phones = kana_to_phonemes(word.kana);
    if (phones.empty()) continue;  // only a ー with nothing to lengthen
    transcript.words.push_back({word.surface, std::move(phones)});
    read_words.push_back(std::move(word));
  }
  if (transcript.words.empty())
    throw Error("no Japanese words to read in \"" + std::string(text) + "\"; give the transcript in kana or kanji");
  // Devoicing depends on the neighbours across word boundaries, up to a pause.
  std::vector<DevoicingPhone> stretch;
  for (size_t w = 0; w < transcript.words.size(); ++w) {
    if (read_words[w].after_break) {
      devoice_between_voiceless(stretch);
      stretch.clear();
    }
    append_for_devoicing(stretch, transcript.words[w].phones, read_words[w]);
  }
  devoice_between_voiceless(stretch);
  return transcript;
}

}  // namespace vocalip
