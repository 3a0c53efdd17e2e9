#include "capture/face_landmarks.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>

#include <algorithm>
#include <system_error>

#include "core/error.h"

namespace vocalip::capture_detail {
namespace {

dlib::array2d<unsigned char> to_dlib_image(const GrayFrame& frame) {
  dlib::array2d<unsigned char> image(frame.height, frame.width);
  std::copy(frame.pixels.begin(), frame.pixels.end(), image.begin());
  return image;
}

dlib::shape_predictor load_shape_predictor(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw Error("face landmark model not found: '" + path.string() +
                "'; install Debian's libdlib-data or give the path of shape_predictor_68_face_landmarks.dat");
  dlib::shape_predictor predictor;
  try {
    dlib::deserialize(path.string()) >> predictor;
  } catch (const dlib::error&) {
    throw Error("not a dlib face landmark model: '" + path.string() + "'; use shape_predictor_68_face_landmarks.dat");
  }
  if (predictor.num_parts() != 68)
    throw Error("face landmark model '" + path.string() + "' has " + std::to_string(predictor.num_parts()) +
                " points, not 68; use shape_predictor_68_face_landmarks.dat");
  return predictor;
}

}  // namespace

struct FaceLandmarker::Impl {
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  dlib::shape_predictor predictor;
  unsigned long chip_size;
};

FaceLandmarker::FaceLandmarker(const std::filesystem::path& landmark_model, int chip_size)
    : impl_(std::make_unique<Impl>()) {
  impl_->predictor = load_shape_predictor(landmark_model);
  impl_->chip_size = static_cast<unsigned long>(std::max(chip_size, 1));
}

FaceLandmarker::~FaceLandmarker() = default;

std::vector<FaceBox> FaceLandmarker::detect_faces(const GrayFrame& frame) {
  std::vector<dlib::rectangle> found = impl_->detector(to_dlib_image(frame));
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.area() > b.area(); });
  std::vector<FaceBox> boxes;
  for (const dlib::rectangle& r : found)
    boxes.push_back({double(r.left()), double(r.top()), double(r.right()), double(r.bottom())});
  return boxes;
}

bool FaceLandmarker::face_near(const GrayFrame& frame, const FaceBox& box) {
  // The box is resampled to a little above the detector's 80-pixel window, inside a margin of a quarter box:
  // the detector's pyramid then covers faces from about 0.6 to 1.4 times the box, offset by up to a quarter.
  constexpr double kBoxPixels = 100, kMargin = 0.25;
  const dlib::drectangle face(box.left, box.top, box.right, box.bottom);
  const double side = kBoxPixels * (1 + 2 * kMargin);
  const dlib::chip_details area(dlib::centered_drect(dlib::center(face), face.width() * (1 + 2 * kMargin),
                                                     face.height() * (1 + 2 * kMargin)),
                                dlib::chip_dims(static_cast<unsigned long>(side), static_cast<unsigned long>(side)));
  dlib::array2d<unsigned char> chip;
  dlib::extract_image_chip(to_dlib_image(frame), area, chip);
  return !impl_->detector(chip).empty();
}

FaceShape FaceLandmarker::fit(const GrayFrame& frame, const FaceBox& box) const {
  const dlib::drectangle face(box.left, box.top, box.right, box.bottom);
  // The model reads pixels outside the face box too (the detector's box cuts through the chin and the brows):
  // the chip reaches half a box beyond each side so that those reads see the face, not the chip's black border.
  const dlib::chip_details chip_area(dlib::centered_drect(dlib::center(face), 2 * face.width(), 2 * face.height()),
                                     dlib::chip_dims(impl_->chip_size, impl_->chip_size));
  dlib::array2d<unsigned char> chip;
  dlib::extract_image_chip(to_dlib_image(frame), chip_area, chip);
  const dlib::point_transform_affine frame_to_chip = dlib::get_mapping_to_chip(chip_area);
  const dlib::rectangle face_in_chip(dlib::drectangle(frame_to_chip(face.tl_corner()), frame_to_chip(face.br_corner())));
  const dlib::full_object_detection shape = impl_->predictor(chip, face_in_chip);
  const dlib::point_transform_affine chip_to_frame = dlib::inv(frame_to_chip);
  FaceShape points;
  for (unsigned long i = 0; i < points.size(); ++i) {
    const dlib::dpoint p = chip_to_frame(dlib::dpoint(shape.part(i)));
    points[i] = {p.x(), p.y()};
  }
  return points;
}

}  // namespace vocalip::capture_detail
