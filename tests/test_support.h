#pragma once
// Helpers shared by the tests: where the shared real-data corpus is, temporary folders, running the CLI.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace vocalip::testing {

// ../shared/data (or $VOCALIP_SHARED_DATA); empty path if it does not exist.
std::filesystem::path shared_data();

// Skips the current test with a clear message when shared data (or a sub-path of it) is absent.
#define VOCALIP_REQUIRE_SHARED_DATA(sub)                                                        \
  do {                                                                                          \
    if (::vocalip::testing::shared_data().empty() ||                                            \
        !std::filesystem::exists(::vocalip::testing::shared_data() / (sub)))                    \
      GTEST_SKIP() << "shared data not found (" << (sub) << "); set VOCALIP_SHARED_DATA";       \
  } while (0)

// A fresh empty directory, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs a shell command (a pipeline too) and captures its stdout and stderr.
CommandResult run_shell(const std::string& command);

// Runs the vocalip CLI with the given argument string (shell syntax) and captures its output.
CommandResult run_cli(const std::string& args);

// The message of the vocalip::Error that action throws; "" if it throws none.
std::string error_of(const std::function<void()>& action);

// Pearson correlation of two equally long series.
double correlation(const std::vector<double>& a, const std::vector<double>& b);

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& contents);

}  // namespace vocalip::testing
