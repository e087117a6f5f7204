#include "sigel/sim/gait.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include <fmt/format.h>

#include "sigel/sim/orientation.h"

namespace sigel::sim {

namespace {

bool IsLimbJoint(const mjModel& m, int j) { return m.jnt_type[j] == mjJNT_HINGE || m.jnt_type[j] == mjJNT_SLIDE; }

// per body: the first body of its limb, or -1 (the torso, bodies not below it, jointless chains)
std::vector<int> LimbRoots(const mjModel& m, int torso) {
  const auto nb = static_cast<std::size_t>(m.nbody);
  std::vector<char> jointed(nb, 0);  // the body's subtree holds a limb joint
  for (int j = 0; j < m.njnt; ++j) {
    if (IsLimbJoint(m, j)) jointed[static_cast<std::size_t>(m.jnt_bodyid[j])] = 1;
  }
  for (int b = m.nbody - 1; b > 0; --b) {  // children come after their parents
    if (jointed[static_cast<std::size_t>(b)]) jointed[static_cast<std::size_t>(m.body_parentid[b])] = 1;
  }
  std::vector<int> jointed_children(nb, 0);
  for (int b = 1; b < m.nbody; ++b) {
    if (jointed[static_cast<std::size_t>(b)]) ++jointed_children[static_cast<std::size_t>(m.body_parentid[b])];
  }
  std::vector<int> root(nb, -1);
  for (int b = 1; b < m.nbody; ++b) {
    const int p = m.body_parentid[b];
    if (p == torso || (root[static_cast<std::size_t>(p)] >= 0 && jointed_children[static_cast<std::size_t>(p)] >= 2)) {
      root[static_cast<std::size_t>(b)] = b;
    } else {
      root[static_cast<std::size_t>(b)] = root[static_cast<std::size_t>(p)];
    }
  }
  return root;
}

// per joint: the widest commanded share of the control range among the actuators that move it
std::vector<double> CommandSpans(const Robot& robot, const Trajectory& trajectory) {
  const mjModel& m = robot.model();
  std::vector<double> span(static_cast<std::size_t>(m.njnt), -1.0);
  auto credit = [&](int joint, double s) {
    if (joint >= 0) span[static_cast<std::size_t>(joint)] = std::max(span[static_cast<std::size_t>(joint)], s);
  };
  auto credit_body = [&](int body, double s) {
    for (int j = 0; j < m.njnt; ++j) {
      if (m.jnt_bodyid[j] == body) credit(j, s);
    }
  };
  if (trajectory.control_min().empty()) return span;
  for (int a = 0; a < m.nu; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const ActuatorInfo& info = robot.actuators()[i];
    const double range = std::abs(info.hi - info.lo);
    const double s = range > 0.0 ? (trajectory.control_max()[i] - trajectory.control_min()[i]) / range : 0.0;
    const int id = m.actuator_trnid[2 * a];
    switch (m.actuator_trntype[a]) {
      case mjTRN_JOINT:
      case mjTRN_JOINTINPARENT:
        credit(id, s);
        break;
      case mjTRN_TENDON:
        for (int w = m.tendon_adr[id]; w < m.tendon_adr[id] + m.tendon_num[id]; ++w) {
          if (m.wrap_type[w] == mjWRAP_JOINT) credit(m.wrap_objid[w], s);
          if (m.wrap_type[w] == mjWRAP_SITE) credit_body(m.site_bodyid[m.wrap_objid[w]], s);
        }
        break;
      case mjTRN_SITE:
        credit_body(m.site_bodyid[id], s);
        break;
      default:  // slider-crank: no joint of its own to credit
        break;
    }
  }
  return span;
}

// the period of an oscillation: crossings of its mean, with a hysteresis of a tenth of its
// range so that jitter does not count; 0 without two full half-cycles
double Period(std::span<const double> x, std::span<const double> t) {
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

}  // namespace

Gait DescribeGait(const Robot& robot, const Trajectory& trajectory) {
  const mjModel& m = robot.model();
  const auto nb = static_cast<std::size_t>(m.nbody - 1);
  const auto nq = static_cast<std::size_t>(m.nq);
  const auto torso = static_cast<std::size_t>(robot.torso());
  assert(trajectory.poses().size() == trajectory.frames() * nb * 7 &&
         trajectory.qpos().size() == trajectory.frames() * nq);
  auto pose = [&](std::size_t f, std::size_t body) { return trajectory.poses().data() + (f * nb + body - 1) * 7; };

  // a blown-up episode ends on non-finite frames (its fitness is the penalty): describe what came before
  std::size_t frames = 0;
  for (; frames < trajectory.frames(); ++frames) {
    bool finite = true;
    for (std::size_t k = 0; k < 7; ++k) finite = finite && std::isfinite(pose(frames, torso)[k]);
    for (std::size_t k = 0; k < nq; ++k) finite = finite && std::isfinite(trajectory.qpos()[frames * nq + k]);
    if (!finite) break;
  }
  Gait g;
  g.frames = static_cast<int>(frames);
  g.recorded = static_cast<int>(trajectory.frames());
  if (frames < 2) return g;
  const std::span<const double> times(trajectory.frame_times().data(), frames);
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

  const std::vector<int> root = LimbRoots(m, robot.torso());
  // per frame and body: does a body of the limb that body starts touch the ground
  std::vector<char> down(frames * static_cast<std::size_t>(m.nbody), 0);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t b = 1; b <= nb; ++b) {
      if (root[b] >= 0 && trajectory.ground_contacts()[f * nb + b - 1] != 0) {
        down[f * static_cast<std::size_t>(m.nbody) + static_cast<std::size_t>(root[b])] = 1;
      }
    }
  }
  auto down_in = [&](std::size_t f, int limb) {
    return down[f * static_cast<std::size_t>(m.nbody) + static_cast<std::size_t>(limb)] != 0;
  };
  const std::vector<double> span = CommandSpans(robot, trajectory);
  std::vector<double> signal(frames);
  std::vector<double> widest_signal(frames);
  for (int limb = 1; limb < m.nbody; ++limb) {
    if (root[static_cast<std::size_t>(limb)] != limb) continue;
    LimbGait l;
    l.name = ObjectName(m, mjOBJ_BODY, limb, "body");
    double widest = -1.0;
    for (int j = 0; j < m.njnt; ++j) {
      if (!IsLimbJoint(m, j) || root[static_cast<std::size_t>(m.jnt_bodyid[j])] != limb) continue;
      const auto adr = static_cast<std::size_t>(m.jnt_qposadr[j]);
      for (std::size_t f = 0; f < frames; ++f) signal[f] = trajectory.qpos()[f * nq + adr];
      const auto [lo, hi] = std::minmax_element(signal.begin(), signal.end());
      JointSwing s;
      s.name = ObjectName(m, mjOBJ_JOINT, j, "joint");
      s.angular = m.jnt_type[j] == mjJNT_HINGE;
      s.range = (*hi - *lo) * (s.angular ? 180.0 / std::numbers::pi : 1.0);
      s.locked =
          std::find(robot.locked_joints().begin(), robot.locked_joints().end(), j) != robot.locked_joints().end();
      s.command_span = span[static_cast<std::size_t>(j)];
      if (s.command_span >= kDrivenSpan && !s.locked) l.driven = true;
      // degrees and metres compared on the scale of what counts as moving
      const double scaled = s.range / (s.angular ? kMovingDegrees : kMovingMetres);
      if (scaled >= 1.0) l.moves = true;
      if (scaled > widest) widest = scaled, widest_signal.swap(signal);
      l.joints.push_back(std::move(s));
    }
    if (l.joints.empty()) continue;
    if (l.moves) l.period = Period(widest_signal, times);
    int on = 0;
    bool seen_ground = false;  // a robot dropped from the air does not touch down in a step
    bool airborne = false;
    double lift_off = 0.0;
    for (std::size_t f = 0; f < frames; ++f) {
      if (down_in(f, limb)) {
        ++on;
        if (airborne && times[f] - lift_off >= kMinFlightSeconds) ++l.touchdowns;
        seen_ground = true;
        airborne = false;
      } else if (seen_ground && !airborne) {
        airborne = true;
        lift_off = times[f];
      }
    }
    l.ground_share = static_cast<double>(on) / static_cast<double>(frames);
    g.limbs.push_back(std::move(l));
  }
  return g;
}

std::string FormatGait(const Gait& g) {
  if (g.frames < 2) {
    return fmt::format(
        "gait: {} of {} frame(s) to describe, too few (a longer --duration, a higher --frame-rate, or an episode "
        "that does not blow up at once)\n",
        g.frames, g.recorded);
  }
  std::string out = fmt::format(
      "gait over {:.2f} s ({} frames): torso {:+.3f} m forward, {:+.3f} m sideways, height {:.3f}..{:.3f} m "
      "(mean {:.3f}), pitch range {:.1f} deg, roll range {:.1f} deg\n",
      g.seconds, g.frames, g.forward, g.sideways, g.height_min, g.height_max, g.height_mean, g.pitch_range,
      g.roll_range);
  if (g.frames < g.recorded) {
    out += fmt::format("  the simulation blew up after these {} of {} frames; the rest is not described\n", g.frames,
                       g.recorded);
  }
  if (g.limbs.empty()) out += "  no limbs: no hinge or slide joint hangs from the torso\n";
  std::size_t width = 4;
  for (const LimbGait& l : g.limbs) width = std::max(width, l.name.size());
  for (const LimbGait& l : g.limbs) {
    std::string joints;
    for (const JointSwing& s : l.joints) {
      if (!joints.empty()) joints += ", ";
      const char* how = s.command_span < 0.0 ? " unactuated" : (s.command_span < kDrivenSpan ? " passive" : "");
      joints += s.locked ? fmt::format("{} locked", s.name)
                         : fmt::format("{} {:.0f}{}{}", s.name, s.angular ? s.range : s.range * 100.0,
                                       s.angular ? " deg" : " cm", how);
    }
    const std::string period = l.period > 0.0 ? fmt::format("period {:.2f} s", l.period) : "no period";
    out += fmt::format("  {:<{}}  {:<7}  on the ground {:3.0f} %, {:3} touchdowns ({:.2f}/s), {}; {}\n", l.name, width,
                       l.driven ? "driven" : (l.moves ? "passive" : "still"), 100.0 * l.ground_share, l.touchdowns,
                       l.touchdowns / g.seconds, period, joints);
  }
  return out;
}

}  // namespace sigel::sim
