#include "sigel/render/frame_renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/render/drawn_geoms.h"
#include "sigel/render/offscreen_context.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/mujoco_ptr.h"

namespace sigel::render {

struct FrameRenderer::Impl {
  sim::ModelPtr model;
  sim::DataPtr data;  // after the model: destroyed before it
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  mjvCamera camera;
  int torso = -1;
  bool context_made = false;            // mjr_freeContext calls OpenGL: only after mjr_makeContext
  std::vector<std::uint8_t> bottom_up;  // as OpenGL reads them
  std::vector<std::uint8_t> top_down;

  Impl() {
    mjv_defaultScene(&scene);
    mjr_defaultContext(&context);
    mjv_defaultOption(&option);
    mjv_defaultCamera(&camera);
  }
  ~Impl() {
    if (context_made) mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

namespace {

// MuJoCo's fonts in three sizes; the overlay stays about the same share of the picture
int FontScale(int height) {
  if (height < 360) return mjFONTSCALE_100;
  if (height < 900) return mjFONTSCALE_150;
  return mjFONTSCALE_200;
}

}  // namespace

FrameRenderer::FrameRenderer(const sim::Robot& robot, int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width < kMinPictureSide || width > kMaxPictureSide || height < kMinPictureSide || height > kMaxPictureSide) {
    throw InputError(fmt::format("--width {} --height {}: the picture's sides must be {}..{} pixels", width, height,
                                 kMinPictureSide, kMaxPictureSide));
  }
  sim::InstallMujocoHandlers();  // mju_error must never exit
  Impl& r = *impl_;
  auto failed = [&robot] {
    return RenderError(fmt::format("{}: cannot set up MuJoCo's renderer: {}", robot.path(), sim::LastMujocoError()));
  };
  auto copy = [&r, &robot, width, height] {
    r.model.reset(mj_copyModel(nullptr, &robot.model()));
    if (r.model == nullptr) return;
    // the offscreen framebuffer is as large as the model's visual settings say: the picture's size
    r.model->vis.global.offwidth = width;
    r.model->vis.global.offheight = height;
    // a body without visual geoms is drawn by its collision shapes: moved into a group MuJoCo shows
    const std::vector<char> drawn = DrawnGeoms(*r.model);
    for (std::size_t g = 0; g < drawn.size(); ++g) {
      if (drawn[g] != 0 && r.model->geom_group[g] >= kShownGeomGroups) r.model->geom_group[g] = 0;
    }
    r.data = sim::MakeData(*r.model);
  };
  if (!sim::GuardMujoco(copy)) throw failed();
  if (r.model == nullptr) throw RenderError(robot.path() + ": MuJoCo could not copy the model for rendering");
  if (r.data == nullptr) throw RenderError(robot.path() + ": MuJoCo could not allocate data for rendering");
  r.torso = robot.torso();
  const int font = FontScale(height);
  auto context = [&r, font] {
    const mjModel& m = *r.model;
    mjv_makeScene(r.model.get(), &r.scene, std::max(2000, 2 * (m.ngeom + m.nsite) + 8 * m.ntendon + 200));
    r.context_made = true;
    mjr_makeContext(r.model.get(), &r.context, font);
    mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  };
  if (!sim::GuardMujoco(context)) throw failed();
  if (r.context.currentBuffer != mjFB_OFFSCREEN || r.context.offWidth != width || r.context.offHeight != height) {
    throw RenderError(fmt::format("{}: MuJoCo's offscreen buffer is {}x{}, not the {}x{} asked for", robot.path(),
                                  r.context.offWidth, r.context.offHeight, width, height));
  }
  const auto bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  r.bottom_up.resize(bytes);
  r.top_down.resize(bytes);
  auto forward = [&r] { mj_forward(r.model.get(), r.data.get()); };
  if (!sim::GuardMujoco(forward)) throw failed();
}

FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::SetPose(std::span<const double> qpos, std::span<const double> mocap) {
  Impl& r = *impl_;
  const mjModel* m = r.model.get();
  mjData* d = r.data.get();
  std::copy(qpos.begin(), qpos.begin() + std::min<std::ptrdiff_t>(m->nq, std::ssize(qpos)), d->qpos);
  for (int b = 0; b < m->nmocap && 7 * (b + 1) <= std::ssize(mocap); ++b) {
    const double* p = mocap.data() + 7 * b;
    std::copy(p, p + 3, d->mocap_pos + 3 * b);
    std::copy(p + 3, p + 7, d->mocap_quat + 4 * b);
  }
  // the position-dependent quantities the scene is built from; no dynamics, no contacts
  auto pose = [m, d] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_camlight(m, d);
    mj_tendon(m, d);
    mj_transmission(m, d);
  };
  if (!sim::GuardMujoco(pose)) {
    mj_resetData(m, d);
    throw RenderError("cannot pose the robot for a frame: " + sim::LastMujocoError());
  }
}

void FrameRenderer::TorsoPosition(double out[3]) const {
  const mjData& d = *impl_->data;
  std::copy(d.xpos + 3 * impl_->torso, d.xpos + 3 * impl_->torso + 3, out);
}

double FrameRenderer::RobotRadius() const {
  const mjModel& m = *impl_->model;
  const mjData& d = *impl_->data;
  const int root = m.body_rootid[impl_->torso];
  const mjtNum* c = d.xpos + 3 * impl_->torso;
  double radius = 0.0;
  for (int g = 0; g < m.ngeom; ++g) {
    const int b = m.geom_bodyid[g];
    if (b == 0 || m.body_rootid[b] != root || m.geom_type[g] == mjGEOM_PLANE) continue;
    const mjtNum* p = d.geom_xpos + 3 * g;
    radius = std::max(radius, std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) + m.geom_rbound[g]);
  }
  return radius;
}

double FrameRenderer::RobotBottom() const {
  const mjModel& m = *impl_->model;
  const mjData& d = *impl_->data;
  const int root = m.body_rootid[impl_->torso];
  double bottom = d.xpos[3 * impl_->torso + 2];
  for (int g = 0; g < m.ngeom; ++g) {
    const int b = m.geom_bodyid[g];
    if (b == 0 || m.body_rootid[b] != root || m.geom_type[g] == mjGEOM_PLANE) continue;
    bottom = std::min(bottom, d.geom_xpos[3 * g + 2] - m.geom_rbound[g]);
  }
  return bottom;
}

double FrameRenderer::fovy() const { return impl_->model->vis.global.fovy; }

void FrameRenderer::Draw(const CameraPose& pose, const std::string& labels, const std::string& values) {
  Impl& r = *impl_;
  r.camera.type = mjCAMERA_FREE;
  std::copy(pose.lookat, pose.lookat + 3, r.camera.lookat);
  r.camera.distance = pose.distance;
  r.camera.azimuth = pose.azimuth;
  r.camera.elevation = pose.elevation;
  const mjrRect viewport = {0, 0, width_, height_};
  const char* label_text = labels.empty() ? nullptr : labels.c_str();
  const char* value_text = values.c_str();
  auto draw = [&r, &viewport, label_text, value_text] {
    mjv_updateScene(r.model.get(), r.data.get(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
    mjr_render(viewport, &r.scene, &r.context);
    if (label_text != nullptr) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label_text, value_text, &r.context);
    mjr_readPixels(r.bottom_up.data(), nullptr, viewport, &r.context);
  };
  if (!sim::GuardMujoco(draw)) throw RenderError("cannot draw a frame: " + sim::LastMujocoError());
  const auto row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(r.top_down.data() + static_cast<std::size_t>(y) * row,
                r.bottom_up.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
}

std::span<const std::uint8_t> FrameRenderer::pixels() const { return impl_->top_down; }

}  // namespace sigel::render
