#pragma once
// Numbers spelled out as English words, one word per element ("twenty", "one"), so that each is a CMU
// dictionary entry.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip::english_numbers {

// Largest value read as a cardinal; longer digit strings are read digit by digit.
inline constexpr std::uint64_t kLargestCardinal = 999'999'999'999;

// 0 -> zero, 21 -> twenty one, 1'200'000 -> one million two hundred thousand.
std::vector<std::string> cardinal(std::uint64_t n);
// 1 -> first, 21 -> twenty first, 100 -> one hundredth.
std::vector<std::string> ordinal(std::uint64_t n);
// As a year: 1984 -> nineteen eighty four, 1905 -> nineteen oh five, 1900 -> nineteen hundred,
// 2005 -> two thousand five, 2024 -> twenty twenty four.
std::vector<std::string> year(std::uint64_t n);
// Each digit on its own: "007" -> zero zero seven.
std::vector<std::string> digits(std::string_view digit_string);
// The plural of a number's last word: eighty -> eighties, six -> sixes (for "the 1980s", "sixes and sevens").
std::string plural(std::string_view number_word);

}  // namespace vocalip::english_numbers
