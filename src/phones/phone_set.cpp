#include "phones/phone_set.h"

#include <algorithm>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"

namespace vocalip {
namespace {

std::string_view embedded_or_throw(std::string_view name) {
  auto text = embedded_file(name);
  if (!text) throw Error("internal: data file " + std::string(name) + " was not embedded; rebuild vocalip");
  return *text;
}

struct GroupTable {
  std::vector<std::string> names;
  std::map<std::string, PhoneKind, std::less<>> kinds;
};

const GroupTable& group_table() {
  static const GroupTable table = [] {
    GroupTable t;
    for (const auto& row : parse_tsv(embedded_or_throw("phones/groups.tsv"))) {
      if (row.fields.size() < 2) throw Error("phones/groups.tsv line " + std::to_string(row.line) + ": expected group<TAB>kind");
      const std::string& kind = row.fields[1];
      PhoneKind k = kind == "vowel" ? PhoneKind::Vowel : kind == "consonant" ? PhoneKind::Consonant : PhoneKind::Pause;
      if (kind != "vowel" && kind != "consonant" && kind != "pause")
        throw Error("phones/groups.tsv line " + std::to_string(row.line) + ": kind must be vowel, consonant or pause");
      t.names.push_back(row.fields[0]);
      t.kinds.emplace(row.fields[0], k);
    }
    return t;
  }();
  return table;
}

}  // namespace

const std::vector<std::string>& lip_groups() { return group_table().names; }

PhoneSet PhoneSet::parse(std::string_view table, std::string_view source_name, const PhoneSet* acoustic_set) {
  const GroupTable& groups = group_table();
  PhoneSet set;
  set.name_ = std::string(source_name);
  for (const auto& row : parse_tsv(table)) {
    auto fail = [&](const std::string& what) {
      throw Error(std::string(source_name) + " line " + std::to_string(row.line) + ": " + what);
    };
    if (row.fields.size() != 4) fail("expected 4 tab-separated fields: phone group targets acoustic");
    PhoneInfo info;
    info.name = row.fields[0];
    info.group = row.fields[1];
    if (info.name.empty()) fail("empty phone name");
    if (set.index_.count(info.name)) fail("phone '" + info.name + "' is listed twice");
    if (info.group == "next") {
      info.kind = PhoneKind::Consonant;
    } else {
      auto kind = groups.kinds.find(info.group);
      if (kind == groups.kinds.end()) fail("unknown lip group '" + info.group + "' (see phones/groups.tsv)");
      info.kind = kind->second;
    }
    if (row.fields[2] != "-") info.targets = split_words(row.fields[2]);
    for (const auto& target : info.targets) {
      auto kind = groups.kinds.find(target);
      if (kind == groups.kinds.end() || kind->second != PhoneKind::Vowel) fail("target '" + target + "' is not a vowel group");
    }
    if ((info.kind == PhoneKind::Vowel) != !info.targets.empty()) fail("vowels, and only vowels, name targets");
    info.acoustic = split_words(row.fields[3]);
    if (info.acoustic.empty()) fail("no acoustic phone");
    // Another language's phones must be realisable by the English acoustic model.
    for (const auto& a : info.acoustic) {
      bool known = !acoustic_set || std::any_of(acoustic_set->phones_.begin(), acoustic_set->phones_.end(),
                                                [&](const PhoneInfo& p) { return p.acoustic == std::vector{a}; });
      if (!known) fail("acoustic phone '" + a + "' is not a phone of the English acoustic model");
    }
    set.index_.emplace(info.name, set.phones_.size());
    set.phones_.push_back(std::move(info));
  }
  if (!set.find(kPause)) throw Error(std::string(source_name) + ": the pause phone 'sil' is missing");
  return set;
}

const PhoneInfo* PhoneSet::find(std::string_view phone) const {
  auto it = index_.find(phone);
  return it == index_.end() ? nullptr : &phones_[it->second];
}

const PhoneInfo& PhoneSet::at(std::string_view phone) const {
  if (const PhoneInfo* info = find(phone)) return *info;
  throw Error("unknown phone '" + std::string(phone) + "' for the " + name_ +
              " phone set; use one of the phones listed in data/" + name_);
}

const PhoneSet& phone_set(Language language) {
  static const PhoneSet english = PhoneSet::parse(embedded_or_throw("phones/en.tsv"), "phones/en.tsv");
  static const PhoneSet japanese = PhoneSet::parse(embedded_or_throw("phones/ja.tsv"), "phones/ja.tsv", &english);
  return language == Language::English ? english : japanese;
}

std::string lip_group(const Timeline& timeline, size_t i) {
  const PhoneSet& set = phone_set(timeline.language);
  for (size_t j = i; j < timeline.segments.size(); ++j) {
    const PhoneInfo& info = set.at(timeline.segments[j].phone);
    if (info.group != "next") return info.group;
  }
  return kPause;  // a closure at the very end holds nothing: the mouth relaxes
}

}  // namespace vocalip
