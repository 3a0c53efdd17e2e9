#include "text/japanese.h"

#include <mecab.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "core/shared_library.h"
#include "core/tsv.h"
#include "core/utf8.h"
#include "text/kana.h"

namespace vocalip {

// ---- MeCab ------------------------------------------------------------------------------------------

namespace {

// The fields of a MeCab feature string (comma-separated).
std::vector<std::string> split_features(std::string_view feature) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    size_t comma = feature.find(',', start);
    fields.emplace_back(feature.substr(start, comma == std::string_view::npos ? feature.npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// Feature columns of Open JTalk's naist-jdic: part of speech (4), conjugation (2), base form, reading,
// pronunciation, accent, accent chain rule. Words the dictionary lacks have only the first 7.
constexpr size_t kPartOfSpeech = 0;
constexpr size_t kPronunciation = 8;
constexpr size_t kAccent = 9;  // "nucleus/morae": the mora (1-based) where the pitch falls, 0 for none

// What MeCab's dicrc must say for this dictionary; Debian's open-jtalk-mecab-naist-jdic ships none.
constexpr std::string_view kDicrc =
    "cost-factor = 800\n"
    "bos-feature = BOS/EOS,*,*,*,*,*,*,*,*\n"
    "eval-size = 8\n"
    "unk-eval-size = 4\n"
    "config-charset = UTF-8\n";

// MeCab 0.996 always reads <dicdir>/dicrc, whatever -r says, so the dictionary is given to it as a
// private folder of links to the dictionary's files beside our dicrc. The folder goes away as soon as
// the model is loaded (the dictionary stays mapped).
class PrivateDictionaryDir {
 public:
  explicit PrivateDictionaryDir(const std::filesystem::path& dictionary_dir) {
    std::error_code no_temp;
    std::filesystem::path temp = std::filesystem::temp_directory_path(no_temp);
    std::string pattern = (temp / "vocalip-mecab-XXXXXX").string();
    if (no_temp || !mkdtemp(pattern.data())) throw Error("cannot create a temporary folder (TMPDIR: '" + temp.string() + "'); set TMPDIR to a writable folder");
    path_ = pattern;
    std::error_code failed;
    for (const char* name : {"sys.dic", "unk.dic", "matrix.bin", "char.bin"})
      if (!failed) std::filesystem::create_symlink(std::filesystem::absolute(dictionary_dir / name), path_ / name, failed);
    std::ofstream rc(path_ / "dicrc");
    rc << kDicrc;
    if (failed || !rc.flush()) {
      std::filesystem::remove_all(path_, failed);
      throw Error("cannot prepare the MeCab dictionary in " + path_.parent_path().string() + "; check that TMPDIR is writable");
    }
  }
  ~PrivateDictionaryDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  PrivateDictionaryDir(const PrivateDictionaryDir&) = delete;
  PrivateDictionaryDir& operator=(const PrivateDictionaryDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// MeCab is opened on first use, not linked: only Japanese text needs it, and loading it cost every other run
// about 1.3 ms. Its C entry points are looked up; the C model is its C++ MeCab::Model (libmecab.cpp casts one to
// the other), whose virtual functions need no symbols. It is never closed.
struct Mecab {
  decltype(&mecab_model_new) model_new = nullptr;
  decltype(&mecab_strerror) error_text = nullptr;

  // Throws Error if MeCab cannot be loaded.
  static const Mecab& get() {
    static const Mecab library;
    if (!library.model_new || !library.error_text)
      throw Error(std::string("cannot load MeCab's library ") + VOCALIP_MECAB_SONAME + "; install libmecab2");
    return library;
  }
  std::string last_error() const { return error_text(nullptr); }

 private:
  Mecab() {
    const SharedLibrary library(VOCALIP_MECAB_SONAME);
    library.bind(model_new, "mecab_model_new");
    library.bind(error_text, "mecab_strerror");
  }
};

MeCab::Model* load_model(const std::filesystem::path& dictionary_dir) {
  for (const char* name : {"sys.dic", "unk.dic", "matrix.bin", "char.bin"})
    if (!std::filesystem::exists(dictionary_dir / name))
      throw Error("no MeCab dictionary in " + dictionary_dir.string() + " (" + name +
                  " missing); install open-jtalk-mecab-naist-jdic or set VOCALIP_MECAB_DIC");
  PrivateDictionaryDir dir(dictionary_dir);
  std::string dicdir = dir.path().string();
  std::string rcfile = (dir.path() / "dicrc").string();
  // argv form, so that a path with spaces stays one argument.
  std::vector<std::string> args = {"mecab", "-d", dicdir, "-r", rcfile};
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  const Mecab& mecab = Mecab::get();
  auto* model = reinterpret_cast<MeCab::Model*>(mecab.model_new(int(argv.size()), argv.data()));
  if (!model)
    throw Error("cannot load the MeCab dictionary in " + dictionary_dir.string() + " (" + mecab.last_error() +
                "); reinstall open-jtalk-mecab-naist-jdic");
  return model;
}

// One unit of the text as the front end sees it: a word with its katakana reading, a pause, a symbol
// that is not spoken (brackets, quotes), or text that has no reading (a kanji the dictionary lacks).
struct Token {
  enum class Kind { Word, Pause, Symbol, Unreadable };
  Kind kind = Kind::Word;
  std::string surface;
  std::string kana;
  int accent_nucleus = 0;     // from the dictionary; Open JTalk keeps that mora voiced
  bool keeps_voice = false;   // fillers are never devoiced
};

Token token_from_node(const MeCab::Node& node) {
  Token token;
  token.surface = std::string(node.surface, node.length);
  std::u32string surface = decode_utf8(token.surface);
  std::vector<std::string> features = split_features(node.feature);
  bool known = node.stat != MECAB_UNK_NODE && features.size() > kPronunciation && features[kPronunciation] != "*";
  if (surface.size() == 1 && is_pause_mark(surface[0])) {
    token.kind = Token::Kind::Pause;
  } else if (known && is_all_kana(features[kPronunciation])) {  // symbols too: Ｋ reads ケイ
    token.kana = features[kPronunciation];
    token.accent_nucleus = features.size() > kAccent ? std::atoi(features[kAccent].c_str()) : 0;
    token.keeps_voice = features[kPartOfSpeech] == "フィラー";
  } else if (auto reading = surface_reading(surface); reading && !reading->empty()) {
    token.kana = *reading;
  } else if (known && features[kPartOfSpeech] == "記号") {
    token.kind = Token::Kind::Symbol;
  } else {
    token.kind = Token::Kind::Unreadable;
  }
  return token;
}

// MeCab splits full-width digits one by one (１２３ -> イチ ニ サン): runs of digits, and the commas and
// points between them, are joined back into one number before they are read.
std::vector<const MeCab::Node*> join_number_runs(const MeCab::Node* first, std::vector<std::string>& surfaces) {
  std::vector<const MeCab::Node*> nodes;
  for (const MeCab::Node* node = first; node; node = node->next) {
    if (node->stat == MECAB_BOS_NODE || node->stat == MECAB_EOS_NODE) continue;
    std::string surface(node->surface, node->length);
    bool touches_previous = node->rlength == node->length;  // no space before it
    // The run must start with a digit (".11" is a point, then 11): only then does surface_reading read it.
    if (!nodes.empty() && touches_previous && is_number_part(decode_utf8(surfaces.back())) &&
        digit_value(decode_utf8(surfaces.back()).front()) && is_number_part(decode_utf8(surface))) {
      surfaces.back() += surface;
      continue;
    }
    nodes.push_back(node);
    surfaces.push_back(surface);
  }
  return nodes;
}

}  // namespace

// ---- Front end --------------------------------------------------------------------------------------

struct JapaneseFrontEnd::Impl {
  std::unique_ptr<MeCab::Model> model;
  std::unique_ptr<MeCab::Tagger> tagger;  // Tagger::parse(Lattice*) is thread-safe; lattices are per call

  std::vector<Token> tokens(std::string_view text) const {
    std::unique_ptr<MeCab::Lattice> lattice(model->createLattice());
    std::string sentence(text);
    lattice->set_sentence(sentence.c_str(), sentence.size());
    if (!tagger->parse(lattice.get())) throw Error(std::string("MeCab could not analyse the text: ") + lattice->what());
    std::vector<std::string> surfaces;
    std::vector<const MeCab::Node*> nodes = join_number_runs(lattice->bos_node(), surfaces);
    std::vector<Token> result;
    for (size_t i = 0; i < nodes.size(); ++i) {
      std::u32string surface = decode_utf8(surfaces[i]);
      if (surfaces[i].size() != nodes[i]->length) {  // a joined number
        result.push_back({Token::Kind::Word, surfaces[i], *surface_reading(surface)});
      } else {
        result.push_back(token_from_node(*nodes[i]));
      }
    }
    return result;
  }
};

JapaneseFrontEnd::JapaneseFrontEnd(const std::filesystem::path& dictionary_dir) : impl_(std::make_unique<Impl>()) {
  impl_->model.reset(load_model(dictionary_dir));
  impl_->tagger.reset(impl_->model->createTagger());
  if (!impl_->tagger) throw Error("cannot start MeCab: " + Mecab::get().last_error());
}
JapaneseFrontEnd::~JapaneseFrontEnd() = default;
JapaneseFrontEnd::JapaneseFrontEnd(JapaneseFrontEnd&&) noexcept = default;
JapaneseFrontEnd& JapaneseFrontEnd::operator=(JapaneseFrontEnd&&) noexcept = default;

std::filesystem::path JapaneseFrontEnd::default_dictionary_dir() {
  const char* env = std::getenv("VOCALIP_MECAB_DIC");
  return env && *env ? env : VOCALIP_MECAB_DIC_DIR;
}

std::vector<std::string> JapaneseFrontEnd::readings(std::string_view text) const {
  std::vector<std::string> kana;
  for (const Token& token : impl_->tokens(text))
    if (token.kind == Token::Kind::Word) kana.push_back(token.kana);
  return kana;
}

namespace {

// A phone of the utterance as devoicing sees it: the phone, and whether Open JTalk keeps it voiced.
struct DevoicingPhone {
  std::string* phone;
  bool keeps_voice = false;
};

bool is_voiceless_consonant(std::string_view phone) {
  static const std::set<std::string, std::less<>> voiceless = {"k", "ky", "s", "sh", "t", "ty", "ch", "ts", "h", "hy", "f", "p", "py"};
  return voiceless.count(phone) > 0;
}

// Consonant pairs around an i or u that Open JTalk leaves voiced (a fricative before a like one).
bool is_voicing_exception(std::string_view before, std::string_view after) {
  static const std::set<std::pair<std::string_view, std::string_view>> pairs = {
      {"s", "s"}, {"s", "sh"}, {"f", "f"}, {"f", "h"}, {"f", "hy"}, {"h", "f"}, {"h", "h"}, {"h", "hy"}};
  return pairs.count({before, after}) > 0;
}

// Open JTalk's rule for vowels the dictionary does not mark: i and u between voiceless consonants lose
// their voice, except at the accent nucleus, in fillers, between like fricatives, and never two morae in
// a row. A stretch ends at a pause.
void devoice_between_voiceless(const std::vector<DevoicingPhone>& phones) {
  for (size_t i = 1; i + 1 < phones.size(); ++i) {
    std::string& vowel = *phones[i].phone;
    if ((vowel != "i" && vowel != "u") || phones[i].keeps_voice) continue;
    const std::string& before = *phones[i - 1].phone;
    const std::string& after = *phones[i + 1].phone;
    bool previous_mora_devoiced = i >= 2 && (*phones[i - 2].phone == "I" || *phones[i - 2].phone == "U");
    if (is_voiceless_consonant(before) && is_voiceless_consonant(after) && !is_voicing_exception(before, after) &&
        !previous_mora_devoiced)
      vowel = vowel == "i" ? "I" : "U";
  }
}

// Words in order, each with its kana, and whether a pause (or dropped text) comes before it.
struct ReadWord {
  std::string surface;
  std::string kana;
  int accent_nucleus = 0;
  bool keeps_voice = false;
  bool after_break = false;
};

std::vector<ReadWord> words_of(const std::vector<Token>& tokens, std::vector<std::string>* notes) {
  std::vector<ReadWord> words;
  bool after_break = true;
  for (const Token& token : tokens) {
    if (token.kind == Token::Kind::Unreadable && notes) notes->push_back("dropped '" + token.surface + "': it has no Japanese reading");
    if (token.kind == Token::Kind::Symbol) continue;
    if (token.kind != Token::Kind::Word) {
      after_break = true;
      continue;
    }
    // MeCab often splits a long vowel off its word (きょー -> きょ + ー): it belongs to the word before.
    if (token.kana.starts_with("ー") && !words.empty() && !after_break) {
      words.back().surface += token.surface;
      words.back().kana += token.kana;
      continue;
    }
    words.push_back({token.surface, token.kana, token.accent_nucleus, token.keeps_voice, after_break});
    after_break = false;
  }
  return words;
}

// The word's phones for devoicing, with the vowel of the accent nucleus (counted in morae: every vowel,
// long vowels twice, N and cl) kept voiced.
void append_for_devoicing(std::vector<DevoicingPhone>& stretch, std::vector<std::string>& phones, const ReadWord& word) {
  int mora = 0;
  for (std::string& phone : phones) {
    bool vowel = is_short_vowel(phone) || phone.ends_with(":");
    bool at_nucleus = vowel && mora + 1 == word.accent_nucleus;
    stretch.push_back({&phone, word.keeps_voice || at_nucleus});
    if (vowel || phone == "N" || phone == "cl") mora += phone.ends_with(":") ? 2 : 1;
  }
}

}  // namespace

Transcript JapaneseFrontEnd::read(std::string_view text, std::vector<std::string>* notes) const {
  Transcript transcript;
  transcript.language = Language::Japanese;
  limits::check_transcript_bytes(text);
  std::vector<ReadWord> words = words_of(impl_->tokens(text), notes);
  limits::check_transcript_words(words.size());
  std::vector<ReadWord> read_words;
  for (ReadWord& word : words) {
    std::vector<std::string> phones = kana_to_phonemes(word.kana);
    if (phones.empty()) continue;  // only a ー with nothing to lengthen
    transcript.words.push_back({word.surface, std::move(phones)});
    read_words.push_back(std::move(word));
  }
  if (transcript.words.empty())
    throw Error("no Japanese words to read in \"" + std::string(text) + "\"; give the transcript in kana or kanji");
  // Devoicing depends on the neighbours across word boundaries, up to a pause.
  std::vector<DevoicingPhone> stretch;
  for (size_t w = 0; w < transcript.words.size(); ++w) {
    if (read_words[w].after_break) {
      devoice_between_voiceless(stretch);
      stretch.clear();
    }
    append_for_devoicing(stretch, transcript.words[w].phones, read_words[w]);
  }
  devoice_between_voiceless(stretch);
  return transcript;
}

}  // namespace vocalip
