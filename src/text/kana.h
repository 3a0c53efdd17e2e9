#pragma once
// Kana, and the readings of text that the dictionary does not know, by the embedded tables (data/text/*.tsv): kana ->
// Julius / Open JTalk phonemes, digits read as Japanese numbers, latin letters spelled, and the punctuation that
// Japanese reads as a pause. Pure functions; the MeCab front end (japanese.h) reads words with them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

// Katakana or hiragana -> phonemes (a i u e o, long vowels a: ..., N, cl, ky ...), by the table
// data/text/kana_phonemes.tsv. ー lengthens the previous vowel; ’ devoices it. Throws Error on a
// character that is not kana.
std::vector<std::string> kana_to_phonemes(std::string_view kana);

// Whether the phoneme is a short vowel, voiced (a i u e o) or devoiced (A I U E O).
bool is_short_vowel(std::string_view phone);

// Whether the text holds punctuation that Japanese reads as a pause (、。！？… and the like); whether c is one.
bool has_pause_mark(std::string_view text);
bool is_pause_mark(char32_t c);

// Whether the text is kana (and Open JTalk's devoicing mark ’) only, and not empty.
bool is_all_kana(std::string_view text);

// The value of an ASCII or full-width digit.
std::optional<int> digit_value(char32_t c);

// Reading of a surface the dictionary does not know, in katakana: kana as written, digit runs as numbers, latin
// letters spelled; nullopt if any other character is in it.
std::optional<std::string> surface_reading(std::u32string_view surface);

// Whether the surface is a piece of a number: digits, decimal points and thousands commas (ASCII or full width).
bool is_number_part(std::u32string_view surface);

}  // namespace vocalip
