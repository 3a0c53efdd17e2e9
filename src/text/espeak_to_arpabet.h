#pragma once
// espeak-ng's English phoneme mnemonics -> ARPAbet (data/text/espeak_to_arpabet.tsv), shared by the English
// front end (pronunciations of words the CMU dictionary lacks) and English timing (espeak's phoneme events).
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

// The ARPAbet phones (zero, one or two) of one espeak-ng mnemonic; nullptr for a mnemonic the table does
// not know. Pauses are not in the table (see espeak::is_pause). The table is validated against the English
// phone set on first use.
const std::vector<std::string>* arpabet_for_espeak(std::string_view mnemonic);

// A whole word's mnemonics -> ARPAbet. Unknown mnemonics are skipped, and a phone repeated by two
// neighbouring mnemonics (espeak's "U@ r" for an r-coloured vowel before r) is kept once.
std::vector<std::string> espeak_word_to_arpabet(const std::vector<std::string>& mnemonics);

}  // namespace vocalip
