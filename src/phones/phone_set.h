#pragma once
// Phone sets and their lip groups, loaded from the tables in data/phones/ (embedded at build time) and
// validated once. Everything language-specific about phones lives in those tables, not in code.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

enum class PhoneKind { Vowel, Consonant, Pause };

struct PhoneInfo {
  std::string name;
  std::string group;                  // one of lip_groups(); "next" = the group of the following phone
  PhoneKind kind = PhoneKind::Pause;  // from the group
  std::vector<std::string> targets;   // vowels: the target(s) a i u e o it moves through
  std::vector<std::string> acoustic;  // pocketsphinx-en-us phones that realise it
};

class PhoneSet {
 public:
  // Parses a phone table (format: see data/phones/en.tsv). Throws Error naming the line on any problem:
  // unknown group, unknown target, acoustic phone missing from the English set, duplicates.
  static PhoneSet parse(std::string_view table, std::string_view source_name,
                        const PhoneSet* acoustic_set = nullptr);

  const PhoneInfo* find(std::string_view phone) const;
  // Throws Error listing the phone and the set's name if unknown.
  const PhoneInfo& at(std::string_view phone) const;
  const std::vector<PhoneInfo>& phones() const { return phones_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::vector<PhoneInfo> phones_;
  std::map<std::string, size_t, std::less<>> index_;
};

// The 12 lip groups of data/phones/groups.tsv, in table order (5 vowels, 6 consonant groups, sil).
const std::vector<std::string>& lip_groups();

// The built-in phone set of a language (parsed and validated on first use; thread-safe).
const PhoneSet& phone_set(Language language);

// The lip group of segment i of a timeline, resolving "next" (Japanese cl) to the following phone's group.
std::string lip_group(const Timeline& timeline, size_t i);

}  // namespace vocalip
