#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <string>

#include "core/error.h"

namespace vocalip {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

class TemporaryFile {
 public:
  // Creates a new file beside target, named after it, with the permissions a new file normally gets.
  explicit TemporaryFile(const std::filesystem::path& target) {
    std::random_device random;
    std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    for (int attempt = 0; attempt < 100 && descriptor_ < 0; ++attempt) {
      std::string hidden_name = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
      hidden_name += target.filename().string();
      hidden_name += ".tmp-" + std::to_string(random());
      path_ = folder / hidden_name;
      descriptor_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (descriptor_ < 0 && errno != EEXIST)
        throw Error("cannot write to folder " + quoted(folder) + " (" + std::strerror(errno) +
                    "); choose a writable folder for the output");
    }
    if (descriptor_ < 0) throw Error("cannot create a temporary file in " + quoted(folder));
  }

  ~TemporaryFile() {
    if (descriptor_ >= 0) ::close(descriptor_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }

  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  void write(std::string_view contents) {
    while (!contents.empty()) {
      ssize_t written = ::write(descriptor_, contents.data(), contents.size());
      if (written < 0 && errno == EINTR) continue;
      if (written < 0) fail("write");
      contents.remove_prefix(size_t(written));
    }
  }

  // Flushes to disk and renames over target, so that readers see the old file or the whole new one.
  void replace(const std::filesystem::path& target) {
    if (::fsync(descriptor_) != 0) fail("write");
    int closed = ::close(descriptor_);
    descriptor_ = -1;
    if (closed != 0) fail("write");
    if (::rename(path_.c_str(), target.c_str()) != 0)
      throw Error("cannot write " + quoted(target) + " (" + std::strerror(errno) + ")");
    path_.clear();  // renamed: nothing left to remove
  }

 private:
  [[noreturn]] void fail(const char* action) {
    throw Error("cannot " + std::string(action) + " " + quoted(path_) + " (" + std::strerror(errno) + ")");
  }

  std::filesystem::path path_;
  int descriptor_ = -1;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
    throw Error("output folder does not exist: " + quoted(folder) + "; create it first");
  TemporaryFile temporary(path);
  temporary.write(contents);
  temporary.replace(path);
}

}  // namespace vocalip
