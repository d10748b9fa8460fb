#include "frames/display_transform.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "frames/srgb.h"

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace wingbeat::image {

struct DisplayTransform::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
};

DisplayTransform::DisplayTransform() = default;
DisplayTransform::~DisplayTransform() = default;
DisplayTransform::DisplayTransform(DisplayTransform&&) noexcept = default;
DisplayTransform& DisplayTransform::operator=(DisplayTransform&&) noexcept = default;

std::string project_ocio_config() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/wingbeat/ocio/config.ocio";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return WINGBEAT_OCIO_DIR "/config.ocio";
}

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
  return s.empty() ? "none" : s;
}

std::vector<std::string> views_of(const OCIO::Config& config, const char* display) {
  std::vector<std::string> v;
  for (int i = 0; i < config.getNumViews(display); ++i) v.emplace_back(config.getView(display, i));
  return v;
}

std::vector<std::string> looks_of(const OCIO::Config& config) {
  std::vector<std::string> v;
  for (int i = 0; i < config.getNumLooks(); ++i) v.emplace_back(config.getLookNameByIndex(i));
  return v;
}

}  // namespace

DisplayTransform DisplayTransform::make(const DisplayChoice& choice) {
  const bool project = choice.config_path.empty();
  const std::string path = project ? project_ocio_config() : choice.config_path;
  OCIO::ConstConfigRcPtr config;
  try {
    config = OCIO::Config::CreateFromFile(path.c_str());
  } catch (const OCIO::Exception& e) {
    throw DisplayTransformError("OpenColorIO config " + path + ": " + e.what());
  }
  const char* display = config->getDefaultDisplay();
  const std::string view = choice.view.empty() ? config->getDefaultView(display) : choice.view;
  const std::vector<std::string> views = views_of(*config, display);
  if (std::find(views.begin(), views.end(), view) == views.end())
    throw DisplayTransformError("view \"" + view + "\" is not in " + path + " (display \"" +
                                display + "\" has " + join(views) + ")");
  if (!choice.look.empty() && !config->getLook(choice.look.c_str()))
    throw DisplayTransformError("look \"" + choice.look + "\" is not in " + path + " (it has " +
                                join(looks_of(*config)) + ")");

  DisplayTransform t;
  // The project config's standard view is exactly frames/srgb.h: keep that path.
  if (project && view == "standard" && choice.look.empty()) return t;
  t.view_name_ =
      std::string(display) + " / " + view + (choice.look.empty() ? "" : " + " + choice.look);
  t.description_ = t.view_name_ + " (" + path + ")";
  try {
    auto group = OCIO::GroupTransform::Create();
    std::string src = OCIO::ROLE_SCENE_LINEAR;
    if (!choice.look.empty()) {
      auto look = OCIO::LookTransform::Create();
      look->setSrc(src.c_str());
      look->setDst(src.c_str());
      look->setLooks(choice.look.c_str());
      group->appendTransform(look);
    }
    auto dv = OCIO::DisplayViewTransform::Create();
    dv->setSrc(src.c_str());
    dv->setDisplay(display);
    dv->setView(view.c_str());
    group->appendTransform(dv);
    t.impl_ = std::make_unique<Impl>();
    const OCIO::ConstProcessorRcPtr processor = config->getProcessor(group);
    t.impl_->cpu = processor->getDefaultCPUProcessor();
    t.identity_ = std::string("OpenColorIO processor ") + processor->getCacheID();
  } catch (const OCIO::Exception& e) {
    throw DisplayTransformError("OpenColorIO config " + path + ", view \"" + view +
                                "\": " + e.what());
  }
  return t;
}

void DisplayTransform::apply(float* rgb, std::size_t pixels) const {
  if (!impl_) {
    for (std::size_t i = 0; i < 3 * pixels; ++i) rgb[i] = srgb_encode(rgb[i]);
    return;
  }
  // A NaN must not reach the processor's LUT lookups as an index.
  for (std::size_t i = 0; i < 3 * pixels; ++i)
    if (!(rgb[i] == rgb[i])) rgb[i] = 0.0f;
  OCIO::PackedImageDesc desc(rgb, static_cast<long>(pixels), 1, 3);
  impl_->cpu->apply(desc);
}

}  // namespace wingbeat::image
