#pragma once
// Runs a manifest's lines on worker threads. Every line's failure is caught and reported while the other lines
// go on; outputs and their hash sidecars are written atomically (output first, then its hash), so a run that
// is killed leaves whole files only (and its hidden temporary files, which the next run removes), and a re-run
// redoes exactly the lines whose output is missing or stale.
#include <functional>
#include <string>
#include <vector>

#include "batch/batch_line.h"
#include "batch/manifest.h"

namespace vocalip {

struct BatchRunOptions {
  int jobs = 1;        // worker threads, each with its own Aligner
  bool force = false;  // ignore the hashes: run every line
};

struct LineOutcome {
  enum class Status { Done, Skipped, Failed };
  Status status = Status::Failed;
  int line_number = 0;
  std::string audio;
  std::string output;
  std::string error;    // Failed: one line
  std::string warning;  // Done: why its lips are less sure (one line), or empty
  double seconds = 0;   // wall time of the line
};

struct BatchSummary {
  int succeeded = 0;  // done or skipped
  int skipped = 0;
  int failed = 0;
  std::vector<LineOutcome> failures;  // in line order
};

// Invalid manifest lines are reported as failures first. on_line is called once a line, from the workers, one
// call at a time (under a lock), in completion order.
BatchSummary run_batch(const Manifest& manifest, const BatchResources& resources, const BatchRunOptions& options,
                       const std::function<void(const LineOutcome&)>& on_line = {});

// One line with this thread's worker (batch_line.h): skipped if its output exists and its sidecar holds the same hash (unless
// force), else animated and written. Never throws: a failure is an outcome.
LineOutcome run_batch_line(const BatchLine& line, const BatchResources& resources, LineWorker& worker, bool force);

}  // namespace vocalip
