#pragma once
// dlib's face finding and 68-point landmark fit (private to capture/). This and its .cpp are the only places
// that see dlib: its headers are heavy, so the rest of capture/ works with these plain types.
#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "capture/media_file.h"

namespace vocalip::capture_detail {

struct Point2 {
  double x = 0;
  double y = 0;
};

// An axis-aligned face box in frame pixels, like the boxes of dlib's HOG detector.
struct FaceBox {
  double left = 0;
  double top = 0;
  double right = 0;
  double bottom = 0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// dlib/iBUG 68-point numbering (0-based), frame pixels, sub-pixel.
using FaceShape = std::array<Point2, 68>;

class FaceLandmarker {
 public:
  // Loads the landmark model; throws Error if it is missing or not a dlib shape predictor.
  FaceLandmarker(const std::filesystem::path& landmark_model, int chip_size);
  ~FaceLandmarker();
  FaceLandmarker(const FaceLandmarker&) = delete;
  FaceLandmarker& operator=(const FaceLandmarker&) = delete;

  // Frontal faces found by the HOG detector, largest first.
  std::vector<FaceBox> detect_faces(const GrayFrame& frame);
  // Whether the HOG detector sees a frontal face of about the size of `box` around it: the landmark model
  // fits a face-like shape to anything, even a black frame, so a followed box needs this evidence. Searches
  // only a small resampling of the box's surroundings, a fraction of the cost of detect_faces.
  bool face_near(const GrayFrame& frame, const FaceBox& box);
  // The 68 landmarks of the face in `box`, fitted on a chip_size x chip_size resampling of the box: the
  // model's points are whole pixels of the image it sees, so the upscaled chip makes them sub-pixel in the
  // frame.
  FaceShape fit(const GrayFrame& frame, const FaceBox& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip::capture_detail
