#include "text/english_numbers.h"

#include <array>

namespace vocalip::english_numbers {

namespace {

constexpr std::array<std::string_view, 20> kUnits = {
    "zero",    "one",     "two",       "three",    "four",     "five",    "six",
    "seven",   "eight",   "nine",      "ten",      "eleven",   "twelve",  "thirteen",
    "fourteen", "fifteen", "sixteen",  "seventeen", "eighteen", "nineteen"};
constexpr std::array<std::string_view, 10> kTens = {"",      "",      "twenty",  "thirty", "forty",
                                                    "fifty", "sixty", "seventy", "eighty", "ninety"};

struct Scale {
  std::uint64_t value;
  std::string_view name;
};
constexpr std::array<Scale, 3> kScales = {{{1'000'000'000, "billion"}, {1'000'000, "million"}, {1'000, "thousand"}}};

// 1..999 appended to words.
void append_below_thousand(std::uint64_t n, std::vector<std::string>& words) {
  if (n >= 100) {
    words.emplace_back(kUnits[n / 100]);
    words.emplace_back("hundred");
    n %= 100;
  }
  if (n >= 20) {
    words.emplace_back(kTens[n / 10]);
    n %= 10;
  }
  if (n > 0) words.emplace_back(kUnits[n]);
}

// Ordinal of one number word: the irregular ones, then "-y" -> "-ieth", else "-th".
std::string ordinal_word(std::string_view word) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 7> irregular = {
      {{"one", "first"}, {"two", "second"}, {"three", "third"}, {"five", "fifth"}, {"eight", "eighth"},
       {"nine", "ninth"}, {"twelve", "twelfth"}}};
  for (auto [cardinal_form, ordinal_form] : irregular)
    if (word == cardinal_form) return std::string(ordinal_form);
  if (word.ends_with('y')) return std::string(word.substr(0, word.size() - 1)) + "ieth";
  return std::string(word) + "th";
}

}  // namespace

std::vector<std::string> cardinal(std::uint64_t n) {
  if (n == 0) return {"zero"};
  if (n > kLargestCardinal) return digits(std::to_string(n));
  std::vector<std::string> words;
  for (const Scale& scale : kScales) {
    if (n >= scale.value) {
      append_below_thousand(n / scale.value, words);
      words.emplace_back(scale.name);
      n %= scale.value;
    }
  }
  append_below_thousand(n, words);
  return words;
}

std::vector<std::string> ordinal(std::uint64_t n) {
  auto words = cardinal(n);
  words.back() = ordinal_word(words.back());
  return words;
}

std::vector<std::string> year(std::uint64_t n) {
  // Whole thousands and the 2000s up to 2009 are said as cardinals ("two thousand five").
  if (n < 1000 || n > 9999 || n % 1000 < 10) return cardinal(n);
  std::uint64_t century = n / 100;
  std::uint64_t rest = n % 100;
  auto words = cardinal(century);
  if (rest == 0) {
    words.emplace_back("hundred");
  } else {
    if (rest < 10) words.emplace_back("oh");
    auto rest_words = cardinal(rest);
    words.insert(words.end(), rest_words.begin(), rest_words.end());
  }
  return words;
}

std::vector<std::string> digits(std::string_view digit_string) {
  std::vector<std::string> words;
  for (char c : digit_string)
    if (c >= '0' && c <= '9') words.emplace_back(kUnits[c - '0']);
  return words;
}

std::string plural(std::string_view number_word) {
  if (number_word.ends_with('y')) return std::string(number_word.substr(0, number_word.size() - 1)) + "ies";
  if (number_word.ends_with('x')) return std::string(number_word) + "es";
  return std::string(number_word) + "s";
}

}  // namespace vocalip::english_numbers
