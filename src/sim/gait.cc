#include "sigel/sim/gait.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::sim {

namespace {

std::string BodyName(const mjModel& m, int b) {
  const char* n = mj_id2name(&m, mjOBJ_BODY, b);
  return n != nullptr && *n != '\0' ? n : fmt::format("body{}", b);
}

// the torso's child that body b hangs from; -1 if b is not below the torso
int LimbOf(const mjModel& m, int torso, int b) {
  while (b > 0 && m.body_parentid[b] != torso) b = m.body_parentid[b];
  return b > 0 ? b : -1;
}

// the period of an oscillation: crossings of its mean, with a hysteresis of a tenth of its
// range so that jitter does not count; 0 without two full half-cycles
double Period(const std::vector<double>& x, const std::vector<double>& t) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  const double band = 0.1 * (*hi - *lo);
  int side = 0;
  int crossings = 0;
  double first = 0.0;
  double last = 0.0;
  for (std::size_t f = 0; f < x.size(); ++f) {
    const int now = x[f] > mean + band ? 1 : (x[f] < mean - band ? -1 : 0);
    if (now == 0 || now == side) continue;
    if (side != 0) {
      if (crossings == 0) first = t[f];
      last = t[f];
      ++crossings;
    }
    side = now;
  }
  return crossings >= 3 ? 2.0 * (last - first) / (crossings - 1) : 0.0;
}

// how much of its control range the actuator of joint j was commanded over; -1 without one
double CommandSpan(const Robot& robot, const Trajectory& trajectory, int j) {
  const std::span<const ActuatorInfo> actuators = robot.actuators();
  const std::size_t nu = actuators.size();
  for (std::size_t a = 0; a < nu; ++a) {
    if (actuators[a].joint != j) continue;
    double lo = 1e300, hi = -1e300;
    for (std::size_t f = 0; f < trajectory.frames(); ++f) {
      lo = std::min(lo, trajectory.frame_controls()[f * nu + a]);
      hi = std::max(hi, trajectory.frame_controls()[f * nu + a]);
    }
    const double range = std::abs(actuators[a].hi - actuators[a].lo);
    return range > 0.0 ? (hi - lo) / range : 0.0;
  }
  return -1.0;
}

}  // namespace

Gait DescribeGait(const Robot& robot, const Trajectory& trajectory) {
  const mjModel& m = robot.model();
  const std::size_t frames = trajectory.frames();
  if (frames < 2) throw InputError("a gait needs a trajectory of at least two frames");
  const std::vector<double>& times = trajectory.frame_times();
  const auto nb = static_cast<std::size_t>(m.nbody - 1);
  const auto nq = static_cast<std::size_t>(m.nq);
  const auto torso = static_cast<std::size_t>(robot.torso());
  auto pose = [&](std::size_t f, std::size_t body) { return trajectory.poses().data() + (f * nb + body - 1) * 7; };

  Gait g;
  g.frames = static_cast<int>(frames);
  g.seconds = times.back() - times.front();
  g.forward = pose(frames - 1, torso)[0] - pose(0, torso)[0];
  g.sideways = pose(frames - 1, torso)[1] - pose(0, torso)[1];
  g.height_min = g.height_max = pose(0, torso)[2];
  double pitch_lo = 1e9, pitch_hi = -1e9, roll_lo = 1e9, roll_hi = -1e9;
  double roll = 0.0;  // unwrapped: a roll through ±180 degrees counts what it turned, not 360
  for (std::size_t f = 0; f < frames; ++f) {
    const double* p = pose(f, torso);
    g.height_min = std::min(g.height_min, p[2]);
    g.height_max = std::max(g.height_max, p[2]);
    g.height_mean += p[2] / static_cast<double>(frames);
    const auto [pitch, wrapped] = PitchRoll(p + 3);
    roll = f == 0 ? wrapped : roll + std::remainder(wrapped - roll, 360.0);
    pitch_lo = std::min(pitch_lo, pitch), pitch_hi = std::max(pitch_hi, pitch);
    roll_lo = std::min(roll_lo, roll), roll_hi = std::max(roll_hi, roll);
  }
  g.pitch_range = pitch_hi - pitch_lo;
  g.roll_range = roll_hi - roll_lo;

  std::vector<int> limb_of(static_cast<std::size_t>(m.nbody), -1);
  for (int b = 1; b < m.nbody; ++b) limb_of[static_cast<std::size_t>(b)] = LimbOf(m, robot.torso(), b);
  for (int limb = 1; limb < m.nbody; ++limb) {
    if (m.body_parentid[limb] != robot.torso() || limb == robot.torso()) continue;
    LimbGait l;
    l.name = BodyName(m, limb);
    double widest = -1.0;
    std::vector<double> widest_signal;
    std::vector<double> signal(frames);
    for (int j = 0; j < m.njnt; ++j) {
      const int type = m.jnt_type[j];
      if ((type != mjJNT_HINGE && type != mjJNT_SLIDE) || limb_of[static_cast<std::size_t>(m.jnt_bodyid[j])] != limb)
        continue;
      const auto adr = static_cast<std::size_t>(m.jnt_qposadr[j]);
      for (std::size_t f = 0; f < frames; ++f) signal[f] = trajectory.qpos()[f * nq + adr];
      const auto [lo, hi] = std::minmax_element(signal.begin(), signal.end());
      JointSwing s;
      const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
      s.name = name != nullptr && *name != '\0' ? name : fmt::format("joint{}", j);
      s.angular = type == mjJNT_HINGE;
      s.range = (*hi - *lo) * (s.angular ? 180.0 / std::numbers::pi : 1.0);
      s.locked =
          std::find(robot.locked_joints().begin(), robot.locked_joints().end(), j) != robot.locked_joints().end();
      s.command_span = CommandSpan(robot, trajectory, j);
      if (s.command_span >= kDrivenSpan && !s.locked) l.driven = true;
      // degrees and metres compared on the scale of what counts as moving
      const double scaled = s.range / (s.angular ? kMovingDegrees : kMovingMetres);
      if (scaled >= 1.0) l.moves = true;
      if (scaled > widest) widest = scaled, widest_signal = signal;
      l.joints.push_back(std::move(s));
    }
    if (l.joints.empty()) continue;
    if (l.moves) l.period = Period(widest_signal, times);
    int on = 0;
    int off_run = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      bool down = false;
      for (std::size_t b = 1; b <= nb && !down; ++b)
        down = limb_of[b] == limb && trajectory.ground_contacts()[f * nb + b - 1] != 0;
      if (down) {
        ++on;
        if (off_run >= 2) ++l.touchdowns;
        off_run = 0;
      } else {
        ++off_run;
      }
    }
    l.ground_share = static_cast<double>(on) / static_cast<double>(frames);
    g.limbs.push_back(std::move(l));
  }
  return g;
}

std::string FormatGait(const Gait& g) {
  std::string out = fmt::format(
      "gait over {:.2f} s ({} frames): torso {:+.3f} m forward, {:+.3f} m sideways, height {:.3f}..{:.3f} m "
      "(mean {:.3f}), pitch range {:.1f} deg, roll range {:.1f} deg\n",
      g.seconds, g.frames, g.forward, g.sideways, g.height_min, g.height_max, g.height_mean, g.pitch_range,
      g.roll_range);
  std::size_t width = 4;
  for (const LimbGait& l : g.limbs) width = std::max(width, l.name.size());
  for (const LimbGait& l : g.limbs) {
    std::string joints;
    for (const JointSwing& s : l.joints) {
      if (!joints.empty()) joints += ", ";
      joints += s.locked ? fmt::format("{} locked", s.name)
                         : fmt::format("{} {:.0f}{}{}", s.name, s.angular ? s.range : s.range * 100.0,
                                       s.angular ? " deg" : " cm", s.command_span < kDrivenSpan ? " passive" : "");
    }
    const std::string period = l.period > 0.0 ? fmt::format("period {:.2f} s", l.period) : "no period";
    out += fmt::format("  {:<{}}  {:<7}  on the ground {:3.0f} %, {:3} touchdowns ({:.2f}/s), {}; {}\n", l.name, width,
                       l.driven ? "driven" : (l.moves ? "passive" : "still"), 100.0 * l.ground_share, l.touchdowns,
                       g.seconds > 0.0 ? l.touchdowns / g.seconds : 0.0, period, joints);
  }
  return out;
}

}  // namespace sigel::sim
