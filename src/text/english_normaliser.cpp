#include "text/english_normaliser.h"

#include <array>
#include <charconv>
#include <cstdint>
#include <optional>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "core/utf8.h"
#include "text/english_numbers.h"

namespace vocalip {

namespace {

constexpr std::string_view kAbbreviationTable = "text/en_abbreviations.tsv";

// ---- UTF-8 -------------------------------------------------------------------------------------------

struct CodePoint {
  char32_t value = 0;
  size_t length = 1;
};

// The code point at byte i; a malformed byte reads as U+FFFD of length 1, so scanning always advances.
CodePoint decode(std::string_view s, size_t i) {
  auto byte = [&](size_t k) { return static_cast<unsigned char>(s[i + k]); };
  auto continues = [&](size_t count) {
    for (size_t k = 1; k <= count; ++k)
      if (i + k >= s.size() || (byte(k) & 0xC0) != 0x80) return false;
    return true;
  };
  unsigned char c = byte(0);
  if (c < 0x80) return {c, 1};
  if ((c >> 5) == 0x6 && continues(1)) return {char32_t((c & 0x1F) << 6 | (byte(1) & 0x3F)), 2};
  if ((c >> 4) == 0xE && continues(2))
    return {char32_t((c & 0x0F) << 12 | (byte(1) & 0x3F) << 6 | (byte(2) & 0x3F)), 3};
  if ((c >> 3) == 0x1E && continues(3))
    return {char32_t((c & 0x07) << 18 | (byte(1) & 0x3F) << 12 | (byte(2) & 0x3F) << 6 | (byte(3) & 0x3F)), 4};
  return {0xFFFD, 1};
}

bool is_ascii_letter(char32_t c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }

// Letters of any alphabet count (espeak-ng reads "café", "Müller"); punctuation, symbols, emoji and the
// CJK scripts (which espeak's English voice can only name, "Chinese letter") do not.
bool is_letter(char32_t c) {
  if (c < 0x80) return is_ascii_letter(c);
  if (c < 0xC0 || c == 0xD7 || c == 0xF7 || c == 0xFFFD) return false;
  if (c >= 0x2000 && c <= 0x2BFF) return false;    // punctuation, currency, arrows, maths, shapes, dingbats
  if (c >= 0x2E00 && c <= 0x9FFF) return false;    // supplemental punctuation, CJK symbols, kana, ideographs
  if (c >= 0xF900 && c <= 0xFAFF) return false;    // CJK compatibility ideographs
  if (c >= 0xFE00 && c <= 0xFE6F) return false;    // variation selectors, CJK and small form punctuation
  if (c >= 0xFF00 && c <= 0xFFEF) return false;    // full-width forms
  if (c >= 0x1F000 && c <= 0x1FAFF) return false;  // emoji and pictographs
  if (c >= 0xE0000) return false;                  // tags (emoji flags), private use
  return true;
}

bool is_upper_case(char32_t c) {
  return (c >= 'A' && c <= 'Z') || (c >= 0xC0 && c <= 0xDE && c != 0xD7) || (c >= 0x391 && c <= 0x3A9) ||
         (c >= 0x400 && c <= 0x42F);
}

// Lower case for ASCII, Latin-1, Greek and Cyrillic capitals; other letters pass through unchanged
// (dictionary look-up is ASCII, and espeak-ng gets the original spelling anyway).
char32_t to_lower(char32_t c) {
  if (!is_upper_case(c)) return c;
  if (c >= 0x400 && c <= 0x40F) return c + 0x50;
  return c + 0x20;
}

std::string lower_case(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    CodePoint cp = decode(s, i);
    append_utf8(out, to_lower(cp.value));
    i += cp.length;
  }
  return out;
}

// Typographic characters -> their ASCII counterparts, so that one set of rules handles both.
std::optional<std::string_view> plain_replacement(char32_t c) {
  switch (c) {
    case 0x2018: case 0x2019: case 0x201B: case 0x02BC: case 0x2032: case 0x0060: case 0x00B4:
      return "'";
    case 0x201C: case 0x201D: case 0x201E: case 0x201F: case 0x00AB: case 0x00BB: case 0x2033:
      return "\"";
    case 0x2010: case 0x2011: case 0x2212:
      return "-";
    case 0x2012: case 0x2013: case 0x2014: case 0x2015: case 0x2026: case 0x00A0: case 0x202F: case 0x205F:
    case 0x3000:
      return " ";
    case 0x00AD:  // soft hyphen
      return "";
    case 0xFB01:
      return "fi";
    case 0xFB02:
      return "fl";
    default:
      if (c >= 0x2000 && c <= 0x200B) return " ";  // typographic spaces
      return std::nullopt;
  }
}

std::string plain_typography(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    CodePoint cp = decode(text, i);
    if (auto replacement = plain_replacement(cp.value))
      out += *replacement;
    else
      out.append(text.substr(i, cp.length));
    i += cp.length;
  }
  return out;
}

// ---- The abbreviation table ----------------------------------------------------------------------------

EnglishNormaliser::AbbreviationTable load_abbreviations() {
  auto contents = embedded_file(kAbbreviationTable);
  if (!contents) throw Error(std::string(kAbbreviationTable) + " is missing from the build; rebuild vocalip");
  EnglishNormaliser::AbbreviationTable table;
  for (const TsvRow& row : parse_tsv(*contents)) {
    auto where = std::string(kAbbreviationTable) + " line " + std::to_string(row.line) + ": ";
    if (row.fields.size() < 2 || row.fields.size() > 3 || row.fields[0].empty() || row.fields[1].empty())
      throw Error(where + "expected 'written<TAB>spoken[<TAB>spoken before lower case]'; fix the table");
    if (row.fields[0] != lower_case(row.fields[0]))
      throw Error(where + "write '" + row.fields[0] + "' in lower case; matching ignores case");
    EnglishNormaliser::Abbreviation abbreviation{split_words(row.fields[1]), {}};
    if (row.fields.size() == 3) abbreviation.spoken_before_lower_case = split_words(row.fields[2]);
    if (!table.emplace(row.fields[0], std::move(abbreviation)).second)
      throw Error(where + "'" + row.fields[0] + "' is listed twice; keep one row");
  }
  return table;
}

// ---- Reading tokens ------------------------------------------------------------------------------------

constexpr std::string_view kOpeningPunctuation = "\"([{<*_";
constexpr std::string_view kClosingPunctuation = "\")]}>*_!?,;:.";

struct Currency {
  char32_t symbol;
  std::string_view unit, units, subunit, subunits;
};
constexpr std::array<Currency, 3> kCurrencies = {{{U'$', "dollar", "dollars", "cent", "cents"},
                                                 {U'£', "pound", "pounds", "penny", "pence"},
                                                 {U'€', "euro", "euros", "cent", "cents"}}};

const Currency* find_currency(char32_t c) {
  for (const Currency& currency : kCurrencies)
    if (currency.symbol == c) return &currency;
  return nullptr;
}

std::uint64_t to_number(std::string_view digits) {
  std::uint64_t value = 0;
  std::from_chars(digits.data(), digits.data() + digits.size(), value);
  return value;
}

// The parts of a written number, as found in the text.
struct WrittenNumber {
  bool negative = false;
  const Currency* currency = nullptr;
  std::string integer;   // digits, grouping commas removed
  bool grouped = false;  // written with grouping commas ("1,000")
  std::string fraction;  // digits after the decimal point
  std::string minutes;   // "10:30" -> "30"
  enum class Suffix { None, Ordinal, Plural, Am, Pm } suffix = Suffix::None;
};

class TokenReader {
 public:
  TokenReader(const EnglishNormaliser::AbbreviationTable& abbreviations, const IsKnownWord& is_known,
              std::vector<SpokenWord>& words)
      : abbreviations_(abbreviations), is_known_(is_known), words_(words) {}

  // Reads one whitespace-separated token; the next token decides between "Dr." as doctor or drive.
  void read(std::string_view token, std::string_view next_token) {
    while (!token.empty() && kOpeningPunctuation.find(token.front()) != std::string_view::npos)
      token.remove_prefix(1);
    // Strip closing punctuation one character at a time, so that "etc.)." still finds "etc.".
    while (!token.empty()) {
      if (const auto* abbreviation = find_abbreviation(token)) {
        say_abbreviation(*abbreviation, next_token);
        return;
      }
      if (kClosingPunctuation.find(token.back()) == std::string_view::npos) break;
      token.remove_suffix(1);
    }
    if (is_dotted_acronym(token)) {
      spell_letters(token);
      return;
    }
    read_pieces(strip_quote_apostrophes(token));
  }

 private:
  const EnglishNormaliser::Abbreviation* find_abbreviation(std::string_view written) const {
    auto it = abbreviations_.find(lower_case(written));
    return it == abbreviations_.end() ? nullptr : &it->second;
  }

  static bool starts_with_capital(std::string_view token) {
    while (!token.empty() && kOpeningPunctuation.find(token.front()) != std::string_view::npos)
      token.remove_prefix(1);
    return !token.empty() && is_upper_case(decode(token, 0).value);
  }

  void say(std::string text, std::string spelling) { words_.push_back({std::move(text), std::move(spelling)}); }
  void say(std::string text) { words_.push_back({text, text}); }
  void say(const std::vector<std::string>& texts) {
    for (const auto& text : texts) say(text);
  }

  void say_abbreviation(const EnglishNormaliser::Abbreviation& abbreviation, std::string_view next_token) {
    bool lower_case_follows = !abbreviation.spoken_before_lower_case.empty() && !starts_with_capital(next_token);
    say(lower_case_follows ? abbreviation.spoken_before_lower_case : abbreviation.spoken);
  }

  // "U.S", "e.g" (the final period already stripped): single letters joined by periods.
  static bool is_dotted_acronym(std::string_view token) {
    if (token.size() < 3) return false;
    for (size_t i = 0; i < token.size(); ++i)
      if (i % 2 == 0 ? !is_ascii_letter(token[i]) : token[i] != '.') return false;
    return true;
  }

  void spell_letters(std::string_view token) {
    for (size_t i = 0; i < token.size(); i += 2) say(lower_case(token.substr(i, 1)) + ".", std::string(1, token[i]));
  }

  // Quotes around a word ('hello') and the apostrophe of a plural possessive (the dogs') are not said; an
  // apostrophe the dictionary spells ('cause, goin') is.
  std::string_view strip_quote_apostrophes(std::string_view token) const {
    if (token.starts_with('\'') && !is_known_(lower_case(token)))
      while (token.starts_with('\'')) token.remove_prefix(1);
    if (token.ends_with('\'') && !is_known_(lower_case(token)))
      while (token.ends_with('\'')) token.remove_suffix(1);
    return token;
  }

  // A token is a run of pieces: numbers, words, and symbols (said from the table, or separators).
  void read_pieces(std::string_view token) {
    for (size_t i = 0; i < token.size();) {
      CodePoint cp = decode(token, i);
      if (starts_number(token, i)) {
        i = read_number(token, i);
      } else if (is_letter(cp.value) || (cp.value == '\'' && apostrophe_in_word(token, i, i))) {
        i = read_word(token, i);
      } else {
        if (const auto* abbreviation = find_abbreviation(token.substr(i, cp.length))) say(abbreviation->spoken);
        i += cp.length;
      }
    }
  }

  static bool digit_at(std::string_view token, size_t i) { return i < token.size() && is_digit(token[i]); }

  static bool starts_number(std::string_view token, size_t i) {
    if (digit_at(token, i)) return true;
    CodePoint cp = decode(token, i);
    if (find_currency(cp.value)) return digit_at(token, i + cp.length);
    return i == 0 && token[i] == '-' && digit_at(token, i + 1);  // a minus sign, not a hyphen
  }

  // An apostrophe before a letter (don't, 'cause) or closing a word (goin') is part of the word; quote
  // apostrophes were stripped before, unless the dictionary spells the word with them.
  static bool apostrophe_in_word(std::string_view token, size_t word_start, size_t i) {
    if (i + 1 < token.size()) return is_letter(decode(token, i + 1).value);
    return i > word_start;
  }

  size_t read_word(std::string_view token, size_t i) {
    size_t start = i;
    while (i < token.size()) {
      CodePoint cp = decode(token, i);
      if (!is_letter(cp.value) && !(cp.value == '\'' && apostrophe_in_word(token, start, i))) break;
      i += cp.length;
    }
    std::string_view word = token.substr(start, i - start);
    if (const auto* abbreviation = find_abbreviation(word))
      say(abbreviation->spoken);
    else
      say(lower_case(word), std::string(word));
    return i;
  }

  static size_t read_digits(std::string_view token, size_t i, std::string& digits) {
    while (digit_at(token, i)) digits += token[i++];
    return i;
  }

  // Exactly `count` digits at i, not followed by another digit.
  static bool digit_group_at(std::string_view token, size_t i, size_t count) {
    for (size_t k = 0; k < count; ++k)
      if (!digit_at(token, i + k)) return false;
    return !digit_at(token, i + count);
  }

  static size_t parse_number(std::string_view token, size_t i, WrittenNumber& number) {
    if (token[i] == '-') {
      number.negative = true;
      ++i;
    }
    CodePoint cp = decode(token, i);
    if ((number.currency = find_currency(cp.value))) i += cp.length;
    i = read_digits(token, i, number.integer);
    if (number.integer.size() <= 3) {
      while (i < token.size() && token[i] == ',' && digit_group_at(token, i + 1, 3)) {
        number.grouped = true;
        i = read_digits(token, i + 1, number.integer);
      }
    }
    if (i + 1 < token.size() && token[i] == '.' && digit_at(token, i + 1)) {
      i = read_digits(token, i + 1, number.fraction);
    } else if (!number.grouped && number.integer.size() <= 2 && i < token.size() && token[i] == ':' &&
               digit_group_at(token, i + 1, 2) && to_number(token.substr(i + 1, 2)) < 60) {
      number.minutes = token.substr(i + 1, 2);
      i += 3;
    }
    return parse_suffix(token, i, number);
  }

  // "21st", "1980s", "1980's", "10am": letters that belong to the number rather than being a word.
  static size_t parse_suffix(std::string_view token, size_t i, WrittenNumber& number) {
    size_t end = i;
    if (end < token.size() && token[end] == '\'') ++end;
    while (end < token.size() && is_ascii_letter(token[end])) ++end;
    std::string suffix = lower_case(token.substr(i, end - i));
    using Suffix = WrittenNumber::Suffix;
    bool whole = number.fraction.empty() && number.minutes.empty() && !number.currency;
    if (whole && (suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th"))
      number.suffix = Suffix::Ordinal;
    else if (whole && (suffix == "s" || suffix == "'s"))
      number.suffix = Suffix::Plural;
    else if (!number.currency && number.fraction.empty() && (suffix == "am" || suffix == "pm"))
      number.suffix = suffix == "am" ? Suffix::Am : Suffix::Pm;
    else
      return i;
    return end;
  }

  size_t read_number(std::string_view token, size_t i) {
    WrittenNumber number;
    i = parse_number(token, i, number);
    if (number.negative) say("minus");
    if (number.currency)
      say_money(number);
    else
      say(spoken_number(number));
    if (number.suffix == WrittenNumber::Suffix::Am) say("a.m.");
    if (number.suffix == WrittenNumber::Suffix::Pm) say("p.m.");
    return i;
  }

  static std::vector<std::string> spoken_number(const WrittenNumber& number) {
    using namespace english_numbers;
    const std::string& integer = number.integer;
    bool read_as_digits = integer.size() > std::to_string(kLargestCardinal).size() ||
                          (integer.size() > 1 && integer[0] == '0' && !number.grouped);
    std::uint64_t value = read_as_digits ? 0 : to_number(integer);
    std::vector<std::string> words;
    if (read_as_digits)
      words = digits(integer);
    else if (number.suffix == WrittenNumber::Suffix::Ordinal)
      words = ordinal(value);
    else if (!number.grouped && number.fraction.empty() && integer.size() == 4 && value >= 1100 && value <= 2099)
      words = year(value);
    else
      words = cardinal(value);
    if (number.suffix == WrittenNumber::Suffix::Plural) words.back() = plural(words.back());
    if (!number.fraction.empty()) {
      words.emplace_back("point");
      auto fraction_words = digits(number.fraction);
      words.insert(words.end(), fraction_words.begin(), fraction_words.end());
    }
    if (!number.minutes.empty()) append_minutes(to_number(number.minutes), words);
    return words;
  }

  // "10:00" -> ten o'clock, "10:05" -> ten oh five, "10:30" -> ten thirty.
  static void append_minutes(std::uint64_t minutes, std::vector<std::string>& words) {
    if (minutes == 0) {
      words.emplace_back("o'clock");
      return;
    }
    if (minutes < 10) words.emplace_back("oh");
    auto minute_words = english_numbers::cardinal(minutes);
    words.insert(words.end(), minute_words.begin(), minute_words.end());
  }

  // "$5" -> five dollars, "$1.50" -> one dollar fifty cents, "$0.99" -> ninety nine cents,
  // "$2.5" -> two point five dollars.
  void say_money(const WrittenNumber& number) {
    const Currency& currency = *number.currency;
    std::uint64_t units = to_number(number.integer);
    if (number.fraction.size() != 2) {
      say(spoken_number(number));
      say(std::string(units == 1 && number.fraction.empty() ? currency.unit : currency.units));
      return;
    }
    std::uint64_t subunits = to_number(number.fraction);
    if (units > 0 || subunits == 0) {
      WrittenNumber whole_units = number;
      whole_units.fraction.clear();
      say(spoken_number(whole_units));
      say(std::string(units == 1 ? currency.unit : currency.units));
    }
    if (subunits > 0) {
      say(english_numbers::cardinal(subunits));
      say(std::string(subunits == 1 ? currency.subunit : currency.subunits));
    }
  }

  const EnglishNormaliser::AbbreviationTable& abbreviations_;
  const IsKnownWord& is_known_;
  std::vector<SpokenWord>& words_;
};

}  // namespace

EnglishNormaliser::EnglishNormaliser() : abbreviations_(load_abbreviations()) {}

std::vector<SpokenWord> EnglishNormaliser::normalise(std::string_view text, const IsKnownWord& is_known) const {
  std::vector<SpokenWord> words;
  TokenReader reader(abbreviations_, is_known, words);
  auto tokens = split_words(plain_typography(text));
  for (size_t i = 0; i < tokens.size(); ++i)
    reader.read(tokens[i], i + 1 < tokens.size() ? std::string_view(tokens[i + 1]) : std::string_view());
  return words;
}

}  // namespace vocalip
