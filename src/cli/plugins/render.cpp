// The render plugin: what `vocalip render` runs (src/cli/render_command.cpp registers its options).
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>

#include "cli/plugin_commands.h"
#include "core/error.h"
#include "render/preview.h"
#include "render/video_writer.h"
#include "synth/synthesize.h"

namespace vocalip::cli {
namespace {

constexpr int kMaxSide = 4096;

PreviewLayout parse_size(const std::string& size) {
  std::smatch match;
  if (!std::regex_match(size, match, std::regex(R"((\d{1,5})x(\d{1,5}))")))
    throw Error("--size '" + size + "' must be WIDTHxHEIGHT in pixels, e.g. --size 640x480");
  PreviewLayout layout;
  layout.width = std::stoi(match[1]);
  layout.height = std::stoi(match[2]);
  if (layout.width < 64 || layout.height < 64 || layout.width > kMaxSide || layout.height > kMaxSide || layout.width % 2 ||
      layout.height % 2)
    throw Error("--size '" + size + "': width and height must be even and from 64 to " + std::to_string(kMaxSide));
  return layout;
}

double largest_target_height(const std::vector<BlendTarget>& targets) {
  double largest = 0;
  for (const BlendTarget& target : targets) largest = std::max(largest, target.shape.height);
  return largest;
}

int run_render(const RenderOptions& options) {
  // Everything that can be refused without work is refused first.
  PreviewLayout layout = parse_size(options.size);
  layout.strip = !options.no_strip;
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps))
    throw Error("--fps " + std::to_string(options.fps) + " is out of range; give " + std::to_string(int(kMinFps)) + " to " +
                std::to_string(int(kMaxFps)));
  const std::filesystem::path output(options.output);
  if (output.has_parent_path() && !std::filesystem::is_directory(output.parent_path()))
    throw Error("cannot write '" + options.output + "': the folder does not exist");
  const ChosenModel chosen_model(options.model);
  const UnitModel& model = chosen_model.get();

  Utterance utterance = read_utterance(options.input);
  SynthesisResult result = synthesize(utterance.timeline, model, utterance.synthesis(options.fps));
  PreviewContent content{utterance.timeline, std::move(result.weights), std::move(result.reproduction), utterance.duration,
                         largest_target_height(result.targets)};

  VideoSettings video;
  video.width = layout.width;
  video.height = layout.height;
  video.fps = options.fps;
  video.audio = options.input.audio;
  const size_t frames = preview_frame_count(utterance.duration, options.fps);
  ProgressLine progress("rendering", options.input, frames > 30 * 60);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owned(surface, cairo_surface_destroy);
  // ARGB32 rows are width * 4 bytes (already 4-byte aligned): exactly the BGRA rows the writer sends.
  write_video(options.output, video, frames, [&](size_t frame, std::span<std::uint8_t> bgra) {
    draw_preview_frame(surface, content, layout, frame);
    std::memcpy(bgra.data(), cairo_image_surface_get_data(surface), bgra.size());
    progress(double(frame + 1) / double(frames));
  });
  return 0;
}

}  // namespace
}  // namespace vocalip::cli

extern "C" int vocalip_plugin_run(const void* options) {
  return vocalip::cli::run_render(*static_cast<const vocalip::cli::RenderOptions*>(options));
}
