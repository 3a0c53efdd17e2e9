#pragma once
// A whole file mapped read-only: the acoustic model and the dictionary are read where they lie, so a run neither
// zeroes a buffer for them nor copies them into it (reading them with std::ifstream did both: a fifth of a 3 s
// line), and the pages a run never looks at are never read.
#include <filesystem>
#include <optional>
#include <string_view>

namespace vocalip {

class MappedFile {
 public:
  // The file's bytes, or nullopt if it cannot be opened, is not a regular file or cannot be mapped. An empty
  // file maps to no bytes.
  static std::optional<MappedFile> open(const std::filesystem::path& path);
  MappedFile() = default;  // no file: no bytes
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return bytes_; }
  // Tells the kernel the pages will be read here and there (a bisection), so it maps just them, not their
  // neighbours too.
  void expect_random_reads() const;

 private:
  explicit MappedFile(std::string_view bytes) : bytes_(bytes) {}
  std::string_view bytes_;
};

}  // namespace vocalip
