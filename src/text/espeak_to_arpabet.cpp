#include "text/espeak_to_arpabet.h"

#include <map>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "phones/phone_set.h"

namespace vocalip {

namespace {

constexpr std::string_view kTableName = "text/espeak_to_arpabet.tsv";

using Table = std::map<std::string, std::vector<std::string>, std::less<>>;

Table load_table() {
  auto contents = embedded_file(kTableName);
  if (!contents) throw Error(std::string(kTableName) + " is missing from the build; rebuild vocalip");
  const PhoneSet& english = phone_set(Language::English);
  Table table;
  for (const TsvRow& row : parse_tsv(*contents)) {
    auto where = std::string(kTableName) + " line " + std::to_string(row.line) + ": ";
    if (row.fields.size() != 2) throw Error(where + "expected 'mnemonic<TAB>phones'; fix the table");
    std::vector<std::string> phones;
    if (row.fields[1] != "-") phones = split_words(row.fields[1]);
    for (const auto& phone : phones)
      if (english.find(phone) == nullptr || phone == kPause)
        throw Error(where + "'" + phone + "' is not an English phone (data/phones/en.tsv); fix the table");
    if (!table.emplace(row.fields[0], std::move(phones)).second)
      throw Error(where + "mnemonic '" + row.fields[0] + "' is listed twice; keep one row");
  }
  return table;
}

}  // namespace

const std::vector<std::string>* arpabet_for_espeak(std::string_view mnemonic) {
  static const Table table = load_table();
  auto it = table.find(mnemonic);
  return it == table.end() ? nullptr : &it->second;
}

std::vector<std::string> espeak_word_to_arpabet(const std::vector<std::string>& mnemonics) {
  std::vector<std::string> phones;
  for (const auto& mnemonic : mnemonics) {
    const auto* mapped = arpabet_for_espeak(mnemonic);
    if (mapped == nullptr) continue;
    for (const auto& phone : *mapped)
      if (phones.empty() || phones.back() != phone) phones.push_back(phone);
  }
  return phones;
}

}  // namespace vocalip
