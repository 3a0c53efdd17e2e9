#include "phones/phone_set.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace vocalip {
namespace {

TEST(PhoneSet, EnglishTableHasEveryArpabetPhoneWithAGroup) {
  const PhoneSet& en = phone_set(Language::English);
  EXPECT_EQ(en.phones().size(), 40u);  // 39 ARPAbet phones + sil
  EXPECT_EQ(en.at("P").group, "bilabial");
  EXPECT_EQ(en.at("F").group, "labiodental");
  EXPECT_EQ(en.at("IY").kind, PhoneKind::Vowel);
  EXPECT_EQ(en.at("AY").targets, (std::vector<std::string>{"a", "i"}));
  EXPECT_EQ(en.at(kPause).kind, PhoneKind::Pause);
}

TEST(PhoneSet, JapaneseMapsOntoEnglishAcousticPhones) {
  const PhoneSet& ja = phone_set(Language::Japanese);
  const PhoneSet& en = phone_set(Language::English);
  for (const PhoneInfo& phone : ja.phones())
    for (const std::string& acoustic : phone.acoustic) EXPECT_NE(en.find(acoustic == "SIL" ? "sil" : acoustic), nullptr) << phone.name;
  EXPECT_EQ(ja.at("ts").acoustic, (std::vector<std::string>{"T", "S"}));
  EXPECT_EQ(ja.at("a:").targets, (std::vector<std::string>{"a"}));
}

TEST(PhoneSet, GeminateClosureTakesTheLipsOfTheNextConsonant) {
  Timeline t{Language::Japanese, {{0, 0.1, "i", ""}, {0.1, 0.2, "cl", ""}, {0.2, 0.3, "p", ""}, {0.3, 0.4, "a", ""}}};
  EXPECT_EQ(lip_group(t, 1), "bilabial");
  EXPECT_EQ(lip_group(t, 3), "a");
}

TEST(PhoneSet, EveryGroupIsUsedAndThereAreTwelve) {
  EXPECT_EQ(lip_groups().size(), 12u);
}

TEST(PhoneSet, BadTablesAreRejectedWithTheLine) {
  EXPECT_THROW(PhoneSet::parse("X\tnogroup\t-\tX\nsil\tsil\t-\tSIL\n", "t.tsv"), Error);
  EXPECT_THROW(PhoneSet::parse("A\ta\t-\tA\nsil\tsil\t-\tSIL\n", "t.tsv"), Error);  // vowel without target
  EXPECT_THROW(PhoneSet::parse("A\ta\ta\tA\n", "t.tsv"), Error);                    // no pause
  try {
    PhoneSet::parse("sil\tsil\t-\tSIL\nQ\tvelar\t-\tQQ\n", "t.tsv", &phone_set(Language::English));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

TEST(PhoneSet, UnknownPhoneNamesTheSet) {
  try {
    phone_set(Language::English).at("QX");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("QX"), std::string::npos);
  }
}

}  // namespace
}  // namespace vocalip
