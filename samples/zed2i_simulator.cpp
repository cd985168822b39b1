#include "samples/zed2i_simulator.hpp"

#include <cmath>
#include <future>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/params/check.hpp"
#include "common/params/param_table.hpp"
#include "render/egl_context.hpp"
#include "samples/internal/normal_sampler.hpp"

namespace pccbf::samples {
namespace {

// True if the pixel's depth jumps against a neighbour's (or the neighbour has no hit).
bool Differs(float z, float neighbour, double ratio) {
  return std::isnan(neighbour) || std::abs(neighbour - z) > ratio * z;
}

}  // namespace

void Zed2iSimulatorConfig::Validate() const {
  Zed2iSimulatorConfig copy = *this;
  params::ParamTable table;
  params::TableBuilder(&table).Section(kSection, &copy);
  table.CheckRanges();
  params::CheckOrder(params::Key(kSection, "min_range_m"), min_range_m, params::Order::kLess,
                     params::Key(kSection, "max_range_m"), max_range_m,
                     "the depth range must not be empty");
  const std::string renderer_section = params::Key(kSection, render::SceneRendererConfig::kSection);
  renderer.Validate(renderer_section.c_str());
  params::CheckOrder(params::Key(kSection, "max_range_m"), max_range_m, params::Order::kLess,
                     renderer_section + ".far_m", renderer.far_m,
                     "the renderer must draw everything in range");
  stereo.Validate(params::Key(kSection, StereoDepthConfig::kSection).c_str());
}

double StereoDepthSigmaM(double z_m, double fx_px, const Zed2iSimulatorConfig& config) {
  return z_m * z_m * config.disparity_noise_px / (fx_px * config.baseline_m);
}

void ApplyStereoDepthModel(const Zed2iSimulatorConfig& config, double fx_px,
                           std::int64_t frame_index, DepthFrame* depth) {
  const int width = depth->width_px;
  const int height = depth->height_px;
  PCCBF_DEMAND(depth->depth_m.size() == static_cast<std::size_t>(width) * height);
  const std::vector<float> exact = depth->depth_m;
  float* out = depth->depth_m.data();
  const auto frame = static_cast<std::uint64_t>(frame_index);
  std::seed_seq seed{static_cast<std::uint32_t>(config.seed),
                     static_cast<std::uint32_t>(config.seed >> 32),
                     static_cast<std::uint32_t>(frame), static_cast<std::uint32_t>(frame >> 32)};
  std::mt19937_64 rng(seed);
  static const internal::NormalSampler normal;  // Fixed tables, built once.
  const float no_return = std::numeric_limits<float>::quiet_NaN();
  const float too_far = std::numeric_limits<float>::infinity();
  const double sigma_factor = config.disparity_noise_px / (fx_px * config.baseline_m);
  const double min_range = config.min_range_m;
  const double max_range = config.max_range_m;
  const double ratio = config.edge_jump_ratio;
  const double dropout = config.edge_dropout_probability;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      const float z = exact[i];
      if (std::isnan(z) || z > max_range) {
        out[i] = too_far;
        continue;
      }
      if (z < min_range) {
        out[i] = -too_far;
        continue;
      }
      if (!config.use_noise) continue;
      const bool edge = (u > 0 && Differs(z, exact[i - 1], ratio)) ||
                        (u + 1 < width && Differs(z, exact[i + 1], ratio)) ||
                        (v > 0 && Differs(z, exact[i - width], ratio)) ||
                        (v + 1 < height && Differs(z, exact[i + width], ratio));
      if (edge && internal::NormalSampler::Uniform(rng) < dropout) {
        out[i] = no_return;
        continue;
      }
      out[i] = static_cast<float>(z + sigma_factor * z * z * normal(rng));
    }
  }
}

Zed2iSimulator::Zed2iSimulator(const Scene* scene, Zed2iSimulatorConfig config)
    : scene_(scene), config_(std::move(config)) {
  PCCBF_DEMAND(scene_ != nullptr);
  config_.Validate();
  context_ = std::make_unique<render::EglContext>();
  renderer_ = std::make_unique<render::SceneRenderer>(context_.get(), config_.renderer);
  held_ = std::make_unique<HeldDepth>();
  if (scene_->scenario().camera.depth_model == DepthModel::kStereo) {
    matcher_ = std::make_unique<StereoMatcher>(config_.stereo);
  }
}

// The depth of RenderOverlapped's latest frame with depth: being matched (job) or ready.
struct Zed2iSimulator::HeldDepth {
  bool held = false;
  std::future<void> job;
  ColorFrame left;
  ColorFrame right;
  DepthFrame depth;
};

Zed2iSimulator::~Zed2iSimulator() = default;
Zed2iSimulator::Zed2iSimulator(Zed2iSimulator&&) noexcept = default;
Zed2iSimulator& Zed2iSimulator::operator=(Zed2iSimulator&&) noexcept = default;

CameraModel Zed2iSimulator::camera_model() const {
  CameraModel model;
  model.intrinsics = scene_->scenario().camera.intrinsics;
  model.X_BC = scene_->scenario().camera.X_BC();
  model.frame_id = config_.frame_id;
  model.extrinsic_from_tf = false;
  return model;
}

Eigen::Isometry3d Zed2iSimulator::X_CR() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = config_.baseline_m;
  return X;
}

namespace {

template <typename Frame>
void StampFrame(double t_s, const std::string& frame_id, Frame* frame) {
  frame->stamp_ns = std::llround(t_s * 1e9);
  frame->frame_id = frame_id;
}

// The stereo depth of a drawn pair, stamped at t_s.
void MatchPair(StereoMatcher* matcher, const Zed2iSimulatorConfig& config, double fx_px, const ColorFrame& left,
               const ColorFrame& right, double t_s, DepthFrame* depth) {
  matcher->ComputeDepth(left, right, fx_px, config.baseline_m, config.min_range_m, config.max_range_m, depth);
  StampFrame(t_s, config.frame_id, depth);
}

}  // namespace

void Zed2iSimulator::Draw(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index, DepthFrame* depth,
                          ColorFrame* color, ColorFrame* right) {
  const CameraSetup& camera = scene_->scenario().camera;
  const Eigen::Isometry3d X_WC = X_WB * camera.X_BC();
  const std::vector<render::MeshInstance> meshes = scene_->MeshesAt(t_s);
  if (matcher_ == nullptr) {
    renderer_->Render(camera.intrinsics, X_WC, meshes, depth, color);
    if (depth != nullptr) ApplyStereoDepthModel(config_, camera.intrinsics.fx_px, frame_index, depth);
    return;
  }
  renderer_->Render(camera.intrinsics, X_WC, meshes, nullptr, color);
  ExposeAndAddNoise(config_.stereo, config_.seed, frame_index, 0, color);
  if (right == nullptr) return;
  renderer_->Render(camera.intrinsics, X_WC * X_CR(), meshes, nullptr, right);
  ExposeAndAddNoise(config_.stereo, config_.seed, frame_index, 1, right);
}

void Zed2iSimulator::Render(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index,
                            DepthFrame* depth, ColorFrame* color) {
  if (depth == nullptr && color == nullptr) return;
  if (matcher_ == nullptr) {
    Draw(X_WB, t_s, frame_index, depth, color, nullptr);
    if (depth != nullptr) StampFrame(t_s, config_.frame_id, depth);
  } else {
    ColorFrame* left = color != nullptr ? color : &left_;
    Draw(X_WB, t_s, frame_index, nullptr, left, depth != nullptr ? &right_ : nullptr);
    if (depth != nullptr) MatchPair(matcher_.get(), config_, fx_px(), *left, right_, t_s, depth);
  }
  if (color != nullptr) StampFrame(t_s, config_.frame_id, color);
}

bool Zed2iSimulator::RenderOverlapped(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index,
                                      bool with_depth, ColorFrame* color, DepthFrame* finished) {
  if (!with_depth) {
    Render(X_WB, t_s, frame_index, nullptr, color);
    return false;
  }
  if (matcher_ == nullptr) {
    DepthFrame depth;
    Render(X_WB, t_s, frame_index, &depth, color);
    const bool had = FinishOverlapped(finished);
    held_->depth = std::move(depth);
    held_->held = true;
    return had;
  }
  // This frame's pair is drawn while the previous one may still be matched.
  ColorFrame left, right;
  Draw(X_WB, t_s, frame_index, nullptr, &left, &right);
  if (color != nullptr) {
    *color = left;
    StampFrame(t_s, config_.frame_id, color);
  }
  const bool had = FinishOverlapped(finished);
  HeldDepth& next = *held_;
  next.left = std::move(left);
  next.right = std::move(right);
  // The job holds no pointer into *this, which may move; the matcher and HeldDepth are on the heap.
  next.job = std::async(std::launch::async, [matcher = matcher_.get(), config = config_, fx = fx_px(), &next, t_s]() {
    MatchPair(matcher, config, fx, next.left, next.right, t_s, &next.depth);
  });
  next.held = true;
  return had;
}

bool Zed2iSimulator::FinishOverlapped(DepthFrame* finished) {
  HeldDepth& held = *held_;
  if (!held.held) return false;
  held.held = false;
  if (held.job.valid()) held.job.get();
  *finished = std::move(held.depth);
  held.depth = DepthFrame{};
  return true;
}

}  // namespace pccbf::samples
