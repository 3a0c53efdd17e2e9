#include "text/kana.h"

#include <algorithm>
#include <map>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "core/utf8.h"

namespace vocalip {

namespace {

constexpr char32_t kLongVowelMark = U'ー';
constexpr char32_t kDevoicingMark = U'’';  // Open JTalk's dictionary writes it after a devoiced mora (デス’)

bool is_hiragana(char32_t c) { return c >= U'ぁ' && c <= U'ゖ'; }
bool is_katakana(char32_t c) { return (c >= U'ァ' && c <= U'ヺ') || c == kLongVowelMark; }
bool is_kana(char32_t c) { return is_hiragana(c) || is_katakana(c); }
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
      if (kind == "digit")
        w.digits[int(value)] = kana;
      else if (kind == "place")
        w.places[value] = kana;
      else if (kind == "group")
        w.groups[value] = kana;
      else if (kind == "sandhi")
        w.sandhi[value] = kana;
      else
        bad_row(file, row, "unknown kind '" + kind + "'");
    }
    if (w.digits.size() != 10 || w.places.size() != 3 || w.point.empty())
      throw Error("internal: " + std::string(file) + " is incomplete");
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
    if (auto sound = words.sandhi.find(digit * place); sound != words.sandhi.end())
      out += sound->second;
    else
      out += (digit == 1 ? "" : words.digits.at(digit)) + words.places.at(place);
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
    if (auto sound = words.sandhi.find(group->first); count == 1 && sound != words.sandhi.end())
      out += sound->second;
    else
      out += read_four_digits(count) + group->second;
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
    if (auto digit = digit_value(c))
      (after_point ? fraction : whole) += char('0' + *digit);
    else if (c == U'.' || c == U'．')
      after_point = true;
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
    if (length == 0)
      throw Error("internal: no phonemes for kana '" + encode_utf8(text.substr(i, 1)) + "' in text/kana_phonemes.tsv");
    i += length;
  }
  return phones;
}

bool has_pause_mark(std::string_view text) {
  const auto& marks = pause_marks();
  std::u32string codes = decode_utf8(text);
  return std::any_of(codes.begin(), codes.end(), [&](char32_t c) { return marks.count(c) > 0; });
}

std::optional<int> digit_value(char32_t c) {
  if (c >= U'0' && c <= U'9') return int(c - U'0');
  if (c >= U'０' && c <= U'９') return int(c - U'０');
  return std::nullopt;
}

bool is_short_vowel(std::string_view phone) {
  return phone.size() == 1 && std::string_view("aiueoAIUEO").find(phone[0]) != std::string_view::npos;
}

bool is_pause_mark(char32_t c) { return pause_marks().count(c) > 0; }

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

}  // namespace vocalip
