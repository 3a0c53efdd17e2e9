// VMC protocol output of `vocalip stream --vmc`: a real OSC receiver (a liblo server, as VTuber apps run one) gets
// every frame as one bundle of /VMC/Ext/Blend/Val messages then /VMC/Ext/Blend/Apply, with the stream's weights.
#include <gtest/gtest.h>
#include <lo/lo.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "stream/vmc_sender.h"
#include "test_support.h"

namespace vocalip {
namespace {

const std::vector<std::string> kTargets{"a", "i", "u", "e", "o"};

struct Message {
  std::string path;
  std::string name;  // of a Val
  float value = 0;
};

// What a VMC receiver sees: the messages of each bundle, in order.
class Receiver {
 public:
  Receiver() : thread_(lo_server_thread_new(nullptr, nullptr)) {
    lo_server server = lo_server_thread_get_server(thread_);
    lo_server_add_bundle_handlers(server, &Receiver::bundle_start, &Receiver::bundle_end, this);
    lo_server_thread_add_method(thread_, nullptr, nullptr, &Receiver::on_message, this);
    lo_server_thread_start(thread_);
  }
  ~Receiver() { lo_server_thread_free(thread_); }
  int port() const { return lo_server_thread_get_port(thread_); }

  // The bundles received so far, once `count` have arrived or after 10 s.
  std::vector<std::vector<Message>> wait_for(size_t count) {
    for (int waited = 0; waited < 1000; ++waited) {
      {
        std::lock_guard lock(mutex_);
        if (bundles_.size() >= count) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard lock(mutex_);
    return bundles_;
  }
  size_t loose_messages() {
    std::lock_guard lock(mutex_);
    return loose_;
  }

 private:
  static int bundle_start(lo_timetag, void* self) {
    auto* receiver = static_cast<Receiver*>(self);
    std::lock_guard lock(receiver->mutex_);
    receiver->open_ = true;
    receiver->bundles_.emplace_back();
    return 0;
  }
  static int bundle_end(void* self) {
    auto* receiver = static_cast<Receiver*>(self);
    std::lock_guard lock(receiver->mutex_);
    receiver->open_ = false;
    return 0;
  }
  static int on_message(const char* path, const char* types, lo_arg** argv, int argc, lo_message, void* self) {
    auto* receiver = static_cast<Receiver*>(self);
    std::lock_guard lock(receiver->mutex_);
    Message message{path, "", 0};
    if (argc == 2 && std::string(types) == "sf") {
      // OSC arguments are 4-byte aligned, lo_arg (a union with 64-bit members) wants 8: read the bytes, not the union.
      message.name = reinterpret_cast<const char*>(argv[0]);
      std::memcpy(&message.value, argv[1], sizeof message.value);
    }
    if (receiver->open_)
      receiver->bundles_.back().push_back(message);
    else
      ++receiver->loose_;
    return 0;
  }

  lo_server_thread thread_;
  std::mutex mutex_;
  bool open_ = false;
  std::vector<std::vector<Message>> bundles_;
  size_t loose_ = 0;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

// The bundled example through ffmpeg into `vocalip stream`, as the README's live command does.
testing::CommandResult stream_example(const std::string& args) {
  return testing::run_shell("ffmpeg -loglevel error -i '" VOCALIP_BUILD_DIR
                            "/examples/hello.wav' -f s16le -ar 16000 -ac 1 - 2>/dev/null | '" VOCALIP_CLI_PATH
                            "' stream --text-file '" VOCALIP_SOURCE_DIR "/examples/hello.txt' " +
                            args);
}

void expect_frames_as_bundles(const std::string& names_option, const std::vector<std::string>& names) {
  Receiver receiver;
  const std::string option = names_option.empty() ? "" : " --vmc-names " + names_option;
  testing::CommandResult result = stream_example("--vmc 127.0.0.1:" + std::to_string(receiver.port()) + option);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> lines = lines_of(result.out);
  ASSERT_GT(lines.size(), 100u);
  const std::vector<std::vector<Message>> bundles = receiver.wait_for(lines.size());
  ASSERT_EQ(bundles.size(), lines.size()) << "one bundle a frame";
  EXPECT_EQ(receiver.loose_messages(), 0u) << "every message inside a frame's bundle";
  for (size_t k = 0; k < lines.size(); ++k) {
    const nlohmann::json frame = nlohmann::json::parse(lines[k]);
    ASSERT_EQ(bundles[k].size(), kTargets.size() + 1) << "frame " << k;
    for (size_t n = 0; n < kTargets.size(); ++n) {
      EXPECT_EQ(bundles[k][n].path, "/VMC/Ext/Blend/Val");
      EXPECT_EQ(bundles[k][n].name, names[n]);
      // The JSON line has 4 decimals; the OSC float is the weight itself.
      EXPECT_NEAR(bundles[k][n].value, frame.at(kTargets[n]).get<double>(), 5.1e-5) << "frame " << k << " " << names[n];
    }
    EXPECT_EQ(bundles[k].back().path, "/VMC/Ext/Blend/Apply") << "frame " << k;
  }
}

TEST(VmcCli, EveryFrameReachesAReceiverAsOneBundleOfTheVowelsThenApply) {
  expect_frames_as_bundles("", {"A", "I", "U", "E", "O"});  // VRM 0.x presets: what VMC receivers expect
}

TEST(VmcCli, VrmOneAndARigsOwnNamesAreSentAsGiven) {
  expect_frames_as_bundles("vrm1", {"aa", "ih", "ou", "ee", "oh"});
  expect_frames_as_bundles("MTH_A,MTH_I,MTH_U,MTH_E,MTH_O", {"MTH_A", "MTH_I", "MTH_U", "MTH_E", "MTH_O"});
}

TEST(VmcCli, AWrongAddressIsOneLineBeforeAnyAudioIsRead) {
  for (const std::string& address : {"nohost.invalid:39539", "127.0.0.1", "127.0.0.1:0", "127.0.0.1:http"}) {
    testing::CommandResult result = stream_example("--vmc " + address);
    EXPECT_NE(result.exit_code, 0) << address;
    EXPECT_EQ(result.err.rfind("vocalip: --vmc", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_TRUE(result.out.empty()) << address;
  }
  testing::CommandResult names = stream_example("--vmc 127.0.0.1:39539 --vmc-names A,I,U");
  EXPECT_NE(names.err.find("--vmc-names 'A,I,U'"), std::string::npos) << names.err;
  testing::CommandResult alone = stream_example("--vmc-names vrm1");
  EXPECT_NE(alone.err.find("--vmc-names goes with --vmc"), std::string::npos) << alone.err;
}

TEST(VmcSender, AddressesAndNamesParse) {
  EXPECT_EQ(parse_vmc_address("127.0.0.1:39539").host, "127.0.0.1");
  EXPECT_EQ(parse_vmc_address("127.0.0.1:39539").port, "39539");
  EXPECT_EQ(parse_vmc_address("[::1]:39540").host, "::1");
  EXPECT_EQ(parse_vmc_address("studio-pc.local:39539").host, "studio-pc.local");
  for (const char* bad : {"", ":39539", "host:", "host:65536", "host:-1", "host:123456"})
    EXPECT_THROW(parse_vmc_address(bad), Error) << bad;
  EXPECT_EQ(vmc_blend_names("vrm0", kTargets), (std::vector<std::string>{"A", "I", "U", "E", "O"}));
  EXPECT_EQ(vmc_blend_names("vrm1", kTargets), (std::vector<std::string>{"aa", "ih", "ou", "ee", "oh"}));
  EXPECT_THROW(vmc_blend_names("A,I,,E,O", kTargets), Error);
  EXPECT_THROW(vmc_blend_names("vrm2", kTargets), Error);
}

}  // namespace
}  // namespace vocalip
