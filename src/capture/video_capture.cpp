#include "capture/video_capture.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "capture/face_landmarks.h"
#include "capture/media_file.h"
#include "core/error.h"

namespace vocalip {
namespace {

using capture_detail::FaceBox;
using capture_detail::FaceLandmarker;
using capture_detail::FaceShape;
using capture_detail::GrayFrame;
using capture_detail::GrayFrameReader;
using capture_detail::Point2;

// Landmark numbers (dlib/iBUG 68-point, 0-based).
constexpr int kNoseTop = 27, kNoseTip = 33, kEyesEnd = 47;
constexpr int kRightEyeOuter = 36, kRightEyeInner = 39, kLeftEyeInner = 42, kLeftEyeOuter = 45;
constexpr int kMouthLeft = 48, kMouthRight = 54, kOuterLipTop = 51, kOuterLipBottom = 57;
constexpr int kInnerLipTop = 62, kInnerLipBottom = 66;

// Sanity limits of a fit, in interocular distances. The README's tracker rejects an interocular distance
// outside 0.75..1.33 of its value at the last detection (the face cannot change size that fast), an
// implausible mouth width, and a mouth that slid up towards the nose (seen on s26's moustache).
constexpr double kMinInterocularChange = 0.75, kMaxInterocularChange = 1.33;
constexpr double kMinMouthWidth = 0.5, kMaxMouthWidth = 1.6;
constexpr double kMinNoseToUpperLip = 0.12, kMaxNoseToUpperLip = 0.9;

Point2 midpoint(Point2 a, Point2 b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
double distance(Point2 a, Point2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

Point2 right_eye_centre(const FaceShape& s) { return midpoint(s[kRightEyeOuter], s[kRightEyeInner]); }
Point2 left_eye_centre(const FaceShape& s) { return midpoint(s[kLeftEyeInner], s[kLeftEyeOuter]); }
double interocular(const FaceShape& s) { return distance(right_eye_centre(s), left_eye_centre(s)); }

// Distance from the nose tip down to the top of the upper lip, along the face's own vertical (perpendicular to
// the line between the eyes), so that a tilted head reads the same.
double nose_to_upper_lip(const FaceShape& s) {
  Point2 eyes{left_eye_centre(s).x - right_eye_centre(s).x, left_eye_centre(s).y - right_eye_centre(s).y};
  double length = std::hypot(eyes.x, eyes.y);
  Point2 down{-eyes.y / length, eyes.x / length};
  return (s[kOuterLipTop].x - s[kNoseTip].x) * down.x + (s[kOuterLipTop].y - s[kNoseTip].y) * down.y;
}

// The nose, eyes and mouth (points 27-67) must lie inside the frame; the jaw line may leave it when the chin
// is cut off without making the lips unmeasurable.
bool inside_frame(const FaceShape& s, const GrayFrame& frame) {
  return std::all_of(s.begin() + kNoseTop, s.end(), [&](Point2 p) {
    return p.x >= 0 && p.y >= 0 && p.x <= frame.width - 1 && p.y <= frame.height - 1;
  });
}

bool plausible_face(const FaceShape& s, const GrayFrame& frame) {
  double eyes = interocular(s);
  if (!(eyes > 0) || !inside_frame(s, frame)) return false;
  double mouth_width = distance(s[kMouthLeft], s[kMouthRight]) / eyes;
  double nose_to_lip = nose_to_upper_lip(s) / eyes;
  return mouth_width >= kMinMouthWidth && mouth_width <= kMaxMouthWidth && nose_to_lip >= kMinNoseToUpperLip &&
         nose_to_lip <= kMaxNoseToUpperLip;
}

// The centre of the rigid part of the face (nose and eyes, points 27-47): it moves with the head, not with
// the mouth, so a box placed from it does not drift as the jaw opens and closes.
Point2 rigid_centre(const FaceShape& s) {
  Point2 sum;
  for (int i = kNoseTop; i <= kEyesEnd; ++i) {
    sum.x += s[i].x;
    sum.y += s[i].y;
  }
  const double count = kEyesEnd - kNoseTop + 1;
  return {sum.x / count, sum.y / count};
}

// Where the detector's box sat relative to the landmarks it produced, in interocular units; applied to a later
// frame's landmarks it gives the box the detector would have found there, without running it.
struct BoxPlacement {
  double centre_dx = 0, centre_dy = 0, width = 0, height = 0;

  static BoxPlacement measure(const FaceBox& box, const FaceShape& shape) {
    double eyes = interocular(shape);
    Point2 anchor = rigid_centre(shape);
    return {((box.left + box.right) / 2 - anchor.x) / eyes, ((box.top + box.bottom) / 2 - anchor.y) / eyes,
            box.width() / eyes, box.height() / eyes};
  }

  FaceBox follow(const FaceShape& shape) const {
    double eyes = interocular(shape);
    Point2 anchor = rigid_centre(shape);
    double cx = anchor.x + centre_dx * eyes, cy = anchor.y + centre_dy * eyes;
    double half_width = width * eyes / 2, half_height = height * eyes / 2;
    return {cx - half_width, cy - half_height, cx + half_width, cy + half_height};
  }
};

// Detection on the first frame and whenever a fit fails its checks; in between, each frame's box follows the
// previous frame's nose and eyes, and a followed fit counts only where the detector still sees a face there.
class FaceTracker {
 public:
  explicit FaceTracker(FaceLandmarker& landmarker) : landmarker_(landmarker) {}

  std::optional<FaceShape> track(const GrayFrame& frame) {
    if (frame.damaged) return lost();  // concealed pictures show borrowed or invented pixels, not the lips
    if (previous_) {
      FaceBox box = placement_.follow(*previous_);
      FaceShape shape = landmarker_.fit(frame, box);
      if (plausible_face(shape, frame) && similar_size(shape) && landmarker_.face_near(frame, box))
        return previous_ = shape;
    }
    std::vector<FaceBox> faces = landmarker_.detect_faces(frame);
    if (faces.empty()) return lost();
    FaceShape shape = landmarker_.fit(frame, faces.front());
    if (!plausible_face(shape, frame)) return lost();
    detected_interocular_ = interocular(shape);
    placement_ = BoxPlacement::measure(faces.front(), shape);
    return previous_ = shape;
  }

 private:
  std::optional<FaceShape> lost() {
    previous_.reset();
    return std::nullopt;
  }

  bool similar_size(const FaceShape& shape) const {
    double change = interocular(shape) / detected_interocular_;
    return change >= kMinInterocularChange && change <= kMaxInterocularChange;
  }

  FaceLandmarker& landmarker_;
  std::optional<FaceShape> previous_;  // the last frame's fit, if that frame was tracked
  BoxPlacement placement_;
  double detected_interocular_ = 0;
};

LipFrame measure_lips(double time, const FaceShape& s) {
  LipFrame frame;
  frame.time = time;
  frame.width = distance(s[kMouthLeft], s[kMouthRight]);
  frame.inner_height = distance(s[kInnerLipTop], s[kInnerLipBottom]);
  frame.outer_height = distance(s[kOuterLipTop], s[kOuterLipBottom]);
  frame.face_scale = interocular(s);
  frame.valid = true;
  return frame;
}

LipFrame untracked_frame(double time) {
  LipFrame frame;
  frame.time = time;
  frame.width = frame.inner_height = frame.outer_height = frame.face_scale = std::nan("");
  return frame;
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// Mirrors load_audio's limits (audio/audio.cpp) for audio that comes from a video.
constexpr double kShortestAudio = 0.1;  // seconds
constexpr float kSilencePeak = 1e-4f;   // -80 dBFS

void check_usable_audio(const Audio& audio, const std::filesystem::path& video) {
  if (audio.samples.empty()) throw Error("the audio track of " + quoted(video) + " is empty (no samples)");
  if (audio.duration() < kShortestAudio)
    throw Error("the audio track of " + quoted(video) + " is too short to align (at least 0.1 s needed)");
  float peak = 0;
  for (float sample : audio.samples) peak = std::max(peak, std::abs(sample));
  if (peak < kSilencePeak)
    throw Error("the audio track of " + quoted(video) + " is silent (peak below -80 dBFS); check the recording");
}

}  // namespace

LipTrack capture_lips(const std::filesystem::path& video, const CaptureOptions& options,
                      const CaptureProgressCallback& progress) {
  GrayFrameReader reader(video);  // a file that is no video is refused before the landmark model loads
  FaceLandmarker landmarker(options.landmark_model, options.chip_size);
  const auto next = [&reader](GrayFrame& frame) { return reader.next(frame); };
  const auto wrapped = [&](const CaptureProgress& p) {
    if (progress) progress({p.frames_done, reader.expected_frames()});
  };
  return capture_detail::capture_lips(next, landmarker, video, options.max_bridged_frames, wrapped);
}

LipTrack capture_detail::capture_lips(const std::function<bool(GrayFrame&)>& next_frame, FaceLandmarker& landmarker,
                                      const std::filesystem::path& video, int max_bridged_frames,
                                      const CaptureProgressCallback& progress) {
  FaceTracker tracker(landmarker);
  LipTrack track;
  GrayFrame frame;
  int damaged_frames = 0;
  while (next_frame(frame)) {
    damaged_frames += frame.damaged ? 1 : 0;
    std::optional<FaceShape> face = tracker.track(frame);
    track.frames.push_back(face ? measure_lips(frame.time, *face) : untracked_frame(frame.time));
    if (progress) progress({int(track.frames.size()), 0});
  }
  if (track.frames.empty() || damaged_frames == int(track.frames.size()))
    throw Error("video file is corrupt or truncated: no intact frame could be decoded from " + quoted(video) +
                "; re-export or re-encode it");
  if (count_frames(track).measured == 0)
    throw Error("no face found in any of the " + std::to_string(track.frames.size()) + " frames of " + quoted(video) +
                (damaged_frames > 0 ? " (" + std::to_string(damaged_frames) + " of them damaged)" : std::string()) +
                "; capture needs a frontal, well-lit face at least 80 pixels wide");
  return bridge_short_gaps(std::move(track), max_bridged_frames);
}

CaptureCounts count_frames(const LipTrack& track) {
  CaptureCounts counts;
  counts.frames = int(track.frames.size());
  for (const LipFrame& frame : track.frames) {
    if (!frame.valid)
      ++counts.untracked;
    else if (frame.bridged)
      ++counts.bridged;
    else
      ++counts.measured;
  }
  return counts;
}

Audio extract_audio(const std::filesystem::path& video) {
  Audio audio = capture_detail::decode_audio_track(video);
  check_usable_audio(audio, video);
  return audio;
}

}  // namespace vocalip
