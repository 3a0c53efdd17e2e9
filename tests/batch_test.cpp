// vocalip batch: manifests (CSV, JSON lines, a folder), per-line failures, identical results to single animate
// runs, incremental re-runs and atomic outputs, on real speech (GRID s1 and pocketsphinx-testdata's LibriVox).
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/batch_line.h"
#include "batch/manifest.h"
#include "core/error.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::shared_data;
using testing::TempDir;
using testing::write_file;

const std::filesystem::path kLibrivox = "/usr/share/pocketsphinx/test/data/librivox";

// A shell argument (the paths and texts here hold no single quote).
std::string shell_quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

struct Speech {
  std::filesystem::path audio;
  std::string text;
};

// Six GRID s1 utterances and two LibriVox ones, with their transcripts.
std::vector<Speech> real_speech() {
  std::vector<Speech> speech;
  std::ifstream manifest(shared_data() / "grid/manifest.tsv");
  std::string row;
  std::getline(manifest, row);  // header: speaker id transcript ...
  while (speech.size() < 6 && std::getline(manifest, row)) {
    std::istringstream fields(row);
    std::string speaker, id, transcript;
    std::getline(fields, speaker, '\t');
    std::getline(fields, id, '\t');
    std::getline(fields, transcript, '\t');
    std::filesystem::path audio = shared_data() / "grid" / speaker / "audio" / (id + ".flac");
    if (speaker == "s1" && std::filesystem::exists(audio)) speech.push_back({audio, transcript});
  }
  speech.push_back({kLibrivox / "sense_and_sensibility_01_austen_64kb-0880.wav", "he was not an ill disposed young man"});
  speech.push_back({kLibrivox / "sense_and_sensibility_01_austen_64kb-0890.wav",
                    "unless to be rather cold hearted and rather selfish is to be ill disposed"});
  return speech;
}

#define REQUIRE_REAL_SPEECH()                                \
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");          \
  if (!std::filesystem::exists(kLibrivox / "transcription")) \
  GTEST_SKIP() << "pocketsphinx-testdata not installed (" << kLibrivox << ")"

// A CSV field, quoted ("" for a quote) so that commas and quotes in it are kept.
std::string csv_field(const std::string& text) {
  std::string field = "\"";
  for (char c : text) field += c == '"' ? std::string("\"\"") : std::string(1, c);
  return field + "\"";
}

// The formats cycle so that every line kind is compared, not only JSON.
const std::vector<std::string> kExtensions = {".json", ".csv", ".vmd", ".motion3.json"};

// audio,text,output lines for the speech, outputs line<i><ext> in out_dir.
std::string csv_manifest(const std::vector<Speech>& speech, const std::filesystem::path& out_dir) {
  std::string csv = "audio,text,output\n";
  for (size_t i = 0; i < speech.size(); ++i)
    csv += speech[i].audio.string() + "," + csv_field(speech[i].text) + "," +
           (out_dir / ("line" + std::to_string(i) + kExtensions[i % kExtensions.size()])).string() + "\n";
  return csv;
}

std::filesystem::path output_of(const std::filesystem::path& out_dir, size_t i) {
  return out_dir / ("line" + std::to_string(i) + kExtensions[i % kExtensions.size()]);
}

// The --progress json events of a run, by kind.
std::multimap<std::string, nlohmann::json> events(const std::string& err) {
  std::multimap<std::string, nlohmann::json> by_kind;
  std::istringstream lines(err);
  std::string line;
  while (std::getline(lines, line)) {
    nlohmann::json event = nlohmann::json::parse(line, nullptr, false);
    if (event.is_object() && event.contains("event")) by_kind.emplace(event["event"].get<std::string>(), event);
  }
  return by_kind;
}

std::vector<std::string> temporary_files(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) found.push_back(entry.path().string());
  return found;
}

TEST(BatchManifest, CsvQuotedFieldsEmptyFieldsAndLineNumbers) {
  Manifest manifest = parse_csv_manifest(
      "\xEF\xBB\xBF"
      "output,text,audio,lang\r\n"
      "a.json,\"hello, world\",a.wav,\r\n"
      "b.json,\"say \"\"hi\"\"\nagain\",,en\n"
      "\n"
      "c.json,こんにちは,/abs/c.wav,ja\n",
      "base");
  ASSERT_TRUE(manifest.invalid.empty()) << manifest.invalid.front().reason;
  ASSERT_EQ(manifest.lines.size(), 3u);
  EXPECT_EQ(manifest.lines[0].line_number, 2);
  EXPECT_EQ(manifest.lines[0].text, "hello, world");
  EXPECT_EQ(manifest.lines[0].audio, std::filesystem::path("base/a.wav"));
  EXPECT_EQ(manifest.lines[0].output, std::filesystem::path("base/a.json"));
  EXPECT_EQ(manifest.lines[0].lang, "auto");
  EXPECT_EQ(manifest.lines[1].text, "say \"hi\"\nagain");
  EXPECT_TRUE(manifest.lines[1].audio.empty());
  EXPECT_EQ(manifest.lines[2].line_number, 6);  // the quoted newline and the blank line count
  EXPECT_EQ(manifest.lines[2].audio, std::filesystem::path("/abs/c.wav"));
  EXPECT_EQ(manifest.lines[2].lang, "ja");
}

TEST(BatchManifest, EachBadLineIsReportedWithItsNumberAndReason) {
  Manifest manifest = parse_csv_manifest(
      "audio,text,text_file,lang,output,format\n"
      "a.wav,hello,,en,a.json,\n"       // good
      ",,,en,b.json,\n"                 // no audio and no text (audio alone is recognised)
      "c.wav,hello,,fr,c.json,\n"       // unknown language
      "d.wav,hello,t.txt,en,d.json,\n"  // both text and text_file
      "e.wav,hello,,en,,\n"             // no output
      "f.wav,hello,,en,f.xyz,\n"        // unknown format
      "g.wav,hello,,en,a.json,\n"       // same output as line 2
      "h.wav,hello,en,h.json\n",        // a field short
      "");
  ASSERT_EQ(manifest.lines.size(), 1u);
  std::map<int, std::string> reasons;
  for (const InvalidLine& line : manifest.invalid) reasons[line.line_number] = line.reason;
  ASSERT_EQ(reasons.size(), 7u);
  EXPECT_NE(reasons[3].find("no audio and no text"), std::string::npos);
  EXPECT_NE(reasons[4].find("unknown language 'fr'"), std::string::npos);
  EXPECT_NE(reasons[5].find("both text and text_file"), std::string::npos);
  EXPECT_NE(reasons[6].find("no output"), std::string::npos);
  EXPECT_FALSE(reasons[7].empty());
  EXPECT_NE(reasons[8].find("also the output of line 2"), std::string::npos);
  EXPECT_NE(reasons[9].find("4 fields where the header has 6"), std::string::npos);
  EXPECT_EQ(manifest.invalid[1].audio, "c.wav");
}

TEST(BatchManifest, CsvHeaderMustNameKnownColumnsAndOutput) {
  EXPECT_THROW(parse_csv_manifest("audio,txt,output\n", ""), Error);
  EXPECT_THROW(parse_csv_manifest("audio,text\n", ""), Error);
  EXPECT_THROW(parse_csv_manifest("", ""), Error);
  EXPECT_THROW(parse_csv_manifest("audio,text,output\na.wav,\"open,a.json\n", ""), Error);
}

TEST(BatchManifest, JsonLines) {
  Manifest manifest = parse_json_lines_manifest(
      "{\"audio\":\"a.wav\",\"text\":\"hi, there\",\"output\":\"a.json\",\"format\":\"csv\"}\n"
      "\n"
      "{\"audio\":\"b.wav\",\"text\":\"hi\",\"output\":\"b.json\",\"speed\":\"2\"}\n"
      "{\"audio\":\"c.wav\",\"text\":3,\"output\":\"c.json\"}\n"
      "not json\n",
      "dir");
  ASSERT_EQ(manifest.lines.size(), 1u);
  EXPECT_EQ(manifest.lines[0].format, "csv");
  EXPECT_EQ(manifest.lines[0].text, "hi, there");
  EXPECT_EQ(manifest.lines[0].audio, std::filesystem::path("dir/a.wav"));
  ASSERT_EQ(manifest.invalid.size(), 3u);
  EXPECT_EQ(manifest.invalid[0].line_number, 3);
  EXPECT_NE(manifest.invalid[0].reason.find("unknown key 'speed'"), std::string::npos);
  EXPECT_EQ(manifest.invalid[1].line_number, 4);
  EXPECT_EQ(manifest.invalid[2].line_number, 5);
}

TEST(Batch, EveryOutputEqualsASingleAnimateRunAndJobsDoNotChangeIt) {
  REQUIRE_REAL_SPEECH();
  const std::vector<Speech> speech = real_speech();
  ASSERT_EQ(speech.size(), 8u);
  TempDir dir;
  std::filesystem::create_directories(dir / "one");
  std::filesystem::create_directories(dir / "two");
  write_file(dir / "one.csv", csv_manifest(speech, dir / "one"));
  write_file(dir / "two.csv", csv_manifest(speech, dir / "two"));
  auto one_job = run_cli("batch " + shell_quoted(dir / "one.csv") + " --jobs 1");
  ASSERT_EQ(one_job.exit_code, 0) << one_job.err;
  auto two_jobs = run_cli("batch " + shell_quoted(dir / "two.csv") + " --jobs 2");
  ASSERT_EQ(two_jobs.exit_code, 0) << two_jobs.err;
  for (size_t i = 0; i < speech.size(); ++i) {
    std::filesystem::path single = dir / ("single" + std::to_string(i) + kExtensions[i % kExtensions.size()]);
    auto animate = run_cli("animate " + shell_quoted(speech[i].audio) + " --text " + shell_quoted(speech[i].text) + " -o " +
                           shell_quoted(single));
    ASSERT_EQ(animate.exit_code, 0) << animate.err;
    const std::string expected = read_file(single);
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(read_file(output_of(dir / "one", i)), expected) << "line " << i << " (--jobs 1): " << speech[i].audio;
    EXPECT_EQ(read_file(output_of(dir / "two", i)), expected) << "line " << i << " (--jobs 2): " << speech[i].audio;
  }
}

TEST(Batch, BrokenLinesAreReportedWhileEveryGoodLineCompletes) {
  REQUIRE_REAL_SPEECH();
  const std::vector<Speech> speech = real_speech();
  TempDir dir;
  std::filesystem::create_directories(dir / "out");
  write_file(dir / "corrupt.wav", "this is a text file, not audio\n");
  write_file(dir / "not-a-folder", "a file where the output folder should be\n");
  const std::string out = (dir / "out").string();
  std::string csv = "audio,text,lang,output\n";
  csv += speech[0].audio.string() + "," + speech[0].text + ",en," + out + "/good0.json\n";   // line 2
  csv += (dir / "missing.wav").string() + ",hello there,en," + out + "/missing.json\n";      // line 3
  csv += (dir / "corrupt.wav").string() + ",hello there,en," + out + "/corrupt.json\n";      // line 4
  csv += speech[1].audio.string() + ",,en," + out + "/untranscribed.json\n";                 // line 5: recognised
  csv += speech[2].audio.string() + "," + speech[2].text + ",fr," + out + "/french.json\n";  // line 6
  csv += speech[3].audio.string() + "," + speech[3].text + ",en," + (dir / "not-a-folder/x.json").string() + "\n";  // 7
  csv += speech[6].audio.string() + "," + speech[6].text + ",en," + out + "/good1.json\n";                          // line 8
  write_file(dir / "broken.csv", csv);

  auto run = run_cli("batch " + shell_quoted(dir / "broken.csv") + " --jobs 2 --progress json");
  EXPECT_NE(run.exit_code, 0);
  auto by_kind = events(run.err);
  ASSERT_EQ(by_kind.count("start"), 1u) << run.err;
  EXPECT_EQ(by_kind.find("start")->second["lines"], 7);
  EXPECT_EQ(by_kind.count("done"), 3u) << run.err;
  std::map<int, std::string> errors;
  for (auto [it, end] = by_kind.equal_range("failed"); it != end; ++it)
    errors[it->second["line"].get<int>()] = it->second["error"].get<std::string>();
  ASSERT_EQ(errors.size(), 4u) << run.err;
  EXPECT_NE(errors[3].find("missing.wav"), std::string::npos) << errors[3];
  EXPECT_NE(errors[4].find("corrupt.wav"), std::string::npos) << errors[4];
  EXPECT_TRUE(nlohmann::json::parse(read_file(dir / "out" / "untranscribed.json")).at("recognised").get<bool>());
  EXPECT_NE(errors[6].find("unknown language 'fr'"), std::string::npos) << errors[6];
  EXPECT_NE(errors[7].find("not-a-folder"), std::string::npos) << errors[7];
  const nlohmann::json& finished = by_kind.find("finished")->second;
  EXPECT_EQ(finished["succeeded"], 3);
  EXPECT_EQ(finished["failed"], 4);
  // The summary on stderr names each failure with its line.
  for (int line : {3, 4, 6, 7}) EXPECT_NE(run.err.find("vocalip: line " + std::to_string(line) + " ("), std::string::npos);

  // The good lines are whole (they parse), the bad ones left nothing, and no temporary file is left.
  for (const char* good : {"good0.json", "good1.json"})
    EXPECT_TRUE(nlohmann::json::accept(read_file(dir / "out" / good))) << good;
  for (const char* bad : {"missing.json", "corrupt.json", "french.json"})
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / bad)) << bad;
  EXPECT_EQ(temporary_files(dir.path()), std::vector<std::string>{});
}

TEST(Batch, ReRunSkipsUnchangedLinesAndRedoesOnlyAChangedOne) {
  REQUIRE_REAL_SPEECH();
  std::vector<Speech> speech = real_speech();
  speech.resize(4);
  TempDir dir;
  std::filesystem::create_directories(dir / "out");
  write_file(dir / "m.csv", csv_manifest(speech, dir / "out"));
  const std::string batch = "batch " + shell_quoted(dir / "m.csv") + " --jobs 2 --progress json";
  auto first = run_cli(batch);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(events(first.err).count("done"), 4u);
  // Wall times to the millisecond, written as such.
  for (const auto& [kind, event] : events(first.err))
    if (kind == "done") EXPECT_LE(event.at("seconds").dump().size(), std::string("123.456").size()) << event.dump();
  const std::string line0_before = read_file(output_of(dir / "out", 0));

  auto again = run_cli(batch);
  ASSERT_EQ(again.exit_code, 0) << again.err;  // skipped counts as success
  auto by_kind = events(again.err);
  EXPECT_EQ(by_kind.count("skipped"), 4u) << again.err;
  EXPECT_EQ(by_kind.count("done"), 0u);
  EXPECT_EQ(by_kind.find("finished")->second["skipped"], 4);

  speech[2].text += " again";
  write_file(dir / "m.csv", csv_manifest(speech, dir / "out"));
  auto changed = run_cli(batch);
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  by_kind = events(changed.err);
  ASSERT_EQ(by_kind.count("done"), 1u) << changed.err;
  EXPECT_EQ(by_kind.find("done")->second["line"], 4);  // speech[2] is on manifest line 4
  EXPECT_EQ(by_kind.count("skipped"), 3u);
  EXPECT_EQ(read_file(output_of(dir / "out", 0)), line0_before);

  // A deleted output is made again; --force redoes every line.
  std::filesystem::remove(output_of(dir / "out", 1));
  by_kind = events(run_cli(batch).err);
  EXPECT_EQ(by_kind.count("done"), 1u);
  EXPECT_EQ(events(run_cli(batch + " --force").err).count("done"), 4u);
}

TEST(Batch, KilledRunLeavesOnlyWholeFilesAndTheReRunCompletesTheRest) {
  REQUIRE_REAL_SPEECH();
  std::vector<Speech> speech = real_speech();
  std::vector<Speech> many;
  for (int repeat = 0; repeat < 4; ++repeat) many.insert(many.end(), speech.begin(), speech.end());
  TempDir dir;
  std::filesystem::create_directories(dir / "out");
  write_file(dir / "m.csv", csv_manifest(many, dir / "out"));
  // SIGKILL once four lines are done: no handler can tidy up, as after a crash or a power cut.
  const std::string events_file = shell_quoted(dir / "events");
  write_file(dir / "kill.sh", "'" + std::string(VOCALIP_CLI_PATH) + "' batch " + shell_quoted(dir / "m.csv") +
                                  " --jobs 2 --progress json 2>" + events_file + " &\npid=$!\n" +
                                  "while kill -0 $pid 2>/dev/null && [ \"$(grep -c '\"done\"' " + events_file +
                                  ")\" -lt 4 ]; do sleep 0.02; done\nkill -KILL $pid\nwait $pid\n");
  std::system(("bash " + shell_quoted(dir / "kill.sh")).c_str());
  size_t finished = 0;
  for (size_t i = 0; i < many.size(); ++i) {
    std::filesystem::path output = output_of(dir / "out", i);
    if (!std::filesystem::exists(output)) continue;
    ++finished;
    auto single = run_cli("animate " + shell_quoted(many[i].audio) + " --text " + shell_quoted(many[i].text) + " -o " +
                          shell_quoted(dir / ("single" + kExtensions[i % kExtensions.size()])));
    EXPECT_EQ(read_file(output), read_file(dir / ("single" + kExtensions[i % kExtensions.size()]))) << output;
  }
  EXPECT_GE(finished, 4u);
  EXPECT_LT(finished, many.size());  // 4 done of 32 when the kill is sent
  auto rerun = run_cli("batch " + shell_quoted(dir / "m.csv") + " --jobs 2 --progress json");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  auto by_kind = events(rerun.err);
  // Every whole output is skipped, but for a line killed between its output and its hash (one per worker).
  const size_t skipped = by_kind.count("skipped");
  EXPECT_EQ(skipped + by_kind.count("done"), many.size());
  EXPECT_LE(skipped, finished);
  EXPECT_GE(skipped + 2, finished);
  EXPECT_EQ(temporary_files(dir.path()), std::vector<std::string>{});
}

TEST(Batch, JsonLinesWithJapaneseTextFilesEqualSingleRuns) {
  REQUIRE_REAL_SPEECH();
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech/commonvoice-ja-beatrice-trainer");
  const std::filesystem::path ja = shared_data() / "ja-speech/commonvoice-ja-beatrice-trainer";
  const std::vector<Speech> english = real_speech();
  TempDir dir;
  // Two Japanese lines and an English one on two workers: the Japanese front end is loaded once, on first need.
  struct Line {
    std::filesystem::path audio, text_file;
    std::string lang, output;
  };
  write_file(dir / "en.txt", english[6].text);
  const std::vector<Line> lines = {
      {ja / "common_voice_ja_38833628.flac", ja / "common_voice_ja_38833628.txt", "ja", "ja0.json"},
      {english[6].audio, dir / "en.txt", "en", "en.json"},
      {ja / "common_voice_ja_38843402.flac", ja / "common_voice_ja_38843402.txt", "auto", "ja1.csv"}};
  std::string jsonl;
  for (const Line& line : lines)
    jsonl +=
        nlohmann::json{
            {"audio", line.audio.string()}, {"text_file", line.text_file.string()}, {"lang", line.lang}, {"output", line.output}}
            .dump() +
        "\n";
  write_file(dir / "m.jsonl", jsonl);  // relative outputs: beside the manifest
  auto run = run_cli("batch " + shell_quoted(dir / "m.jsonl") + " --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const Line& line : lines) {
    auto single = run_cli("animate " + shell_quoted(line.audio) + " --text-file " + shell_quoted(line.text_file) + " --lang " +
                          line.lang + " -o " + shell_quoted(dir / ("single-" + line.output)));
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const std::string expected = read_file(dir / ("single-" + line.output));
    ASSERT_FALSE(expected.empty()) << line.output;
    EXPECT_EQ(read_file(dir / line.output), expected) << line.output;
  }
}

TEST(Batch, FolderOfAudioWithSameNamedTranscriptsAndOneWithout) {
  REQUIRE_REAL_SPEECH();
  std::vector<Speech> speech = real_speech();
  TempDir dir;
  std::filesystem::create_directories(dir / "voice");
  for (size_t i = 0; i < 3; ++i) {
    std::filesystem::path audio = dir / "voice" / ("u" + std::to_string(i) + speech[i].audio.extension().string());
    std::filesystem::copy_file(speech[i].audio, audio);
    write_file(std::filesystem::path(audio).replace_extension(".txt"), speech[i].text + "\n");
  }
  std::filesystem::copy_file(speech[6].audio, dir / "voice" / "untranscribed.wav");
  auto run = run_cli("batch " + shell_quoted(dir / "voice") + " --output-dir " + shell_quoted(dir / "anim") + " --progress json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  auto by_kind = events(run.err);
  EXPECT_EQ(by_kind.count("done"), 4u) << run.err;
  // The file without a transcript is animated from its recognised phones, as `animate` without text does.
  auto alone =
      run_cli("animate " + shell_quoted(dir / "voice" / "untranscribed.wav") + " -q -o " + shell_quoted(dir / "alone.json"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(read_file(dir / "anim" / "untranscribed.json"), read_file(dir / "alone.json"));
  EXPECT_TRUE(nlohmann::json::parse(read_file(dir / "alone.json")).at("recognised").get<bool>());
  for (size_t i = 0; i < 3; ++i) {
    auto single =
        run_cli("animate " + shell_quoted(dir / "voice" / ("u" + std::to_string(i) + speech[i].audio.extension().string())) +
                " --text-file " + shell_quoted(dir / "voice" / ("u" + std::to_string(i) + ".txt")) + " -o " +
                shell_quoted(dir / "single.json"));
    ASSERT_EQ(single.exit_code, 0) << single.err;
    EXPECT_EQ(read_file(dir / "anim" / ("u" + std::to_string(i) + ".json")), read_file(dir / "single.json")) << i;
  }
}

// Without a transcript, narrow-band (telephone) audio gets `vocalip animate`'s warning as the line's event and the
// same output as animate; wideband audio neither. The folder and the output folder are given relative to the
// working directory, as people type them (they were once joined to the folder twice).
TEST(Batch, NarrowBandAudioWithoutTextWarnsAsAnimateDoes) {
  const std::filesystem::path example = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
  TempDir dir;
  std::filesystem::create_directories(dir / "voice");
  std::filesystem::copy_file(example, dir / "voice" / "wide.wav");
  ASSERT_EQ(
      testing::run_shell("sox " + shell_quoted(example) + " -r 8000 " + shell_quoted(dir / "voice" / "narrow.wav")).exit_code, 0);
  auto run = testing::run_shell("cd " + shell_quoted(dir.path()) + " && '" + VOCALIP_CLI_PATH +
                                "' batch voice --output-dir anim --progress json </dev/null");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::map<std::string, nlohmann::json> done;
  const auto by_kind = events(run.err);
  for (auto [it, end] = by_kind.equal_range("done"); it != end; ++it)
    done[std::filesystem::path(it->second["audio"].get<std::string>()).filename().string()] = it->second;
  ASSERT_EQ(done.size(), 2u) << run.err;
  ASSERT_TRUE(done["narrow.wav"].contains("warning")) << run.err;
  EXPECT_NE(done["narrow.wav"]["warning"].get<std::string>().find("narrow band"), std::string::npos);
  EXPECT_FALSE(done["wide.wav"].contains("warning")) << run.err;
  for (const char* name : {"narrow", "wide"}) {
    const auto alone = run_cli("animate " + shell_quoted(dir / "voice" / (std::string(name) + ".wav")) + " -q -o " +
                               shell_quoted(dir / (std::string(name) + ".json")));
    ASSERT_EQ(alone.exit_code, 0) << alone.err;
    EXPECT_EQ(read_file(dir / "anim" / (std::string(name) + ".json")), read_file(dir / (std::string(name) + ".json"))) << name;
  }
}

// A line made by an earlier build must not be taken for one of this build's: batch hashes kBatchVersion, and this
// pins that version to what `animate` writes for the bundled example, with its transcript and without (the weights
// to 3 decimals, so that the last bits of the maths library do not count). When it fails, the outputs have changed:
// raise the revision in kBatchVersion (src/batch/batch_line.h) and pin the new pair here.
TEST(Batch, TheVersionInTheHashesFollowsAnimatesOutput) {
  const std::filesystem::path example = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
  const std::filesystem::path text = std::filesystem::path(VOCALIP_SOURCE_DIR) / "examples/hello.txt";
  std::string rounded;
  for (const std::string& transcript : {" --text-file " + text.string(), std::string()}) {
    const testing::CommandResult result = run_cli("animate " + example.string() + transcript + " -q -o -");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const nlohmann::json doc = nlohmann::json::parse(result.out);
    for (const auto& [target, weights] : doc.at("weights").items()) {
      rounded += target;
      for (double w : weights) rounded += " " + std::to_string(std::lround(w * 1000));
    }
  }
  std::uint64_t digest = 14695981039346656037ull;  // FNV-1a
  for (unsigned char c : rounded) digest = (digest ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(digest));
  EXPECT_EQ(std::string(kBatchVersion) + " " + hex, "vocalip 0.1.0, outputs 9 58b4c8e04dc816a8")
      << "animate's output has changed: raise the revision in kBatchVersion (src/batch/batch_line.h), so that batch "
         "re-runs the lines it made before, and pin the new pair here";
}

}  // namespace
}  // namespace vocalip
