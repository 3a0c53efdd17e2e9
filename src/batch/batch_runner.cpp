#include "batch/batch_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"

namespace vocalip {
namespace {

std::string stored_hash(const std::filesystem::path& output) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(output, error)) return {};
  std::ifstream in(hash_file_of(output), std::ios::binary);
  std::string hash;
  in >> hash;
  return hash;
}

// A run that was killed mid-write leaves the hidden temporary file of write_file_atomically beside an output
// (".<name>.tmp-<n>"): those of this manifest's outputs are removed before the lines run again. One pass over
// each output folder, so the cost is linear in the number of files.
void remove_stale_temporary_files(const Manifest& manifest) {
  std::map<std::filesystem::path, std::set<std::string>> names_by_folder;
  for (const BatchLine& line : manifest.lines) {
    std::set<std::string>& names = names_by_folder[line.output.parent_path()];
    names.insert(line.output.filename().string());
    names.insert(hash_file_of(line.output).filename().string());
  }
  for (const auto& [folder, names] : names_by_folder) {
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, error)) {
      std::string name = entry.path().filename().string();
      size_t marker = name.rfind(".tmp-");
      if (name.starts_with(".") && marker != std::string::npos && names.count(name.substr(1, marker - 1)))
        std::filesystem::remove(entry.path(), error);
    }
  }
}

}  // namespace

LineOutcome run_batch_line(const BatchLine& line, const BatchResources& resources, LineWorker& worker, bool force) {
  auto start = std::chrono::steady_clock::now();
  LineOutcome outcome;
  outcome.line_number = line.line_number;
  outcome.audio = line.audio.string();
  outcome.output = line.output.string();
  try {
    std::string hash = line_content_hash(line, resources);
    if (!force && stored_hash(line.output) == hash) {
      outcome.status = LineOutcome::Status::Skipped;
    } else {
      std::string contents = animate_line(line, resources, worker, &outcome.warning);
      write_file_atomically(line.output, contents);
      write_file_atomically(hash_file_of(line.output), hash + "\n");
      outcome.status = LineOutcome::Status::Done;
    }
  } catch (const std::exception& e) {
    // Error is the user's to fix; anything else is still this line's failure only.
    outcome.status = LineOutcome::Status::Failed;
    outcome.error = dynamic_cast<const Error*>(&e) ? e.what() : std::string("internal error: ") + e.what();
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

BatchSummary run_batch(const Manifest& manifest, const BatchResources& resources, const BatchRunOptions& options,
                       const std::function<void(const LineOutcome&)>& on_line) {
  BatchSummary summary;
  std::mutex report_lock;
  auto report = [&](LineOutcome outcome) {
    std::lock_guard lock(report_lock);
    if (outcome.status == LineOutcome::Status::Failed) {
      ++summary.failed;
    } else {
      ++summary.succeeded;
      if (outcome.status == LineOutcome::Status::Skipped) ++summary.skipped;
    }
    if (on_line) on_line(outcome);
    if (outcome.status == LineOutcome::Status::Failed) summary.failures.push_back(std::move(outcome));
  };
  for (const InvalidLine& invalid : manifest.invalid) {
    LineOutcome outcome;
    outcome.line_number = invalid.line_number;
    outcome.audio = invalid.audio;
    outcome.error = invalid.reason;
    report(std::move(outcome));
  }

  remove_stale_temporary_files(manifest);
  std::atomic<size_t> next{0};
  auto work = [&] {
    LineWorker worker;  // this thread's own
    for (size_t i = next++; i < manifest.lines.size(); i = next++)
      report(run_batch_line(manifest.lines[i], resources, worker, options.force));
  };
  size_t jobs = std::clamp<size_t>(size_t(std::max(options.jobs, 1)), 1, std::max<size_t>(manifest.lines.size(), 1));
  std::vector<std::jthread> workers;
  for (size_t j = 1; j < jobs; ++j) workers.emplace_back(work);
  work();
  workers.clear();  // joins

  std::sort(summary.failures.begin(), summary.failures.end(),
            [](const LineOutcome& a, const LineOutcome& b) { return a.line_number < b.line_number; });
  return summary;
}

}  // namespace vocalip
