#include "synth/phone_confusion.h"

#include <charconv>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"

namespace vocalip {

PhoneConfusion phone_confusion_from_counts(const PhoneConfusionCounts& counts) {
  PhoneConfusion confusion;
  for (const auto& [recognised, row] : counts) {
    double total = 0;
    for (const auto& [phone, n] : row) total += double(n);
    std::vector<PhoneConfusion::Outcome>& outcomes = confusion.given[recognised];
    for (const auto& [phone, n] : row) outcomes.push_back({phone, double(n) / total});
  }
  return confusion;
}

PhoneConfusion parse_phone_confusion(std::string_view tsv, std::string_view source) {
  PhoneConfusionCounts counts;
  for (const auto& row : parse_tsv(tsv)) {
    auto fail = [&](const std::string& what) {
      throw Error(std::string(source) + " line " + std::to_string(row.line) + ": " + what);
    };
    if (row.fields.size() != 3) fail("expected 3 tab-separated fields: recognised spoken count");
    const std::string& count = row.fields[2];
    long n = 0;
    auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), n);
    if (error != std::errc() || end != count.data() + count.size() || n <= 0)
      fail("count '" + count + "' is not a positive integer");
    if (row.fields[0].empty() || row.fields[1].empty()) fail("empty phone name");
    if (!counts[row.fields[0]].emplace(row.fields[1], n).second)
      fail("'" + row.fields[0] + "' recognised as '" + row.fields[1] + "' is listed twice");
  }
  return phone_confusion_from_counts(counts);
}

const PhoneConfusion& default_phone_confusion(Language language) {
  auto load = [](const char* name) {
    auto text = embedded_file(name);
    return text ? parse_phone_confusion(*text, name) : PhoneConfusion{};
  };
  static const PhoneConfusion english = load("recognition/en_confusion.tsv");
  static const PhoneConfusion japanese = load("recognition/ja_confusion.tsv");
  return language == Language::Japanese ? japanese : english;
}

}  // namespace vocalip
