// Each fitness function on scripted motions: the torso is moved along a known trajectory (its
// state written directly, no dynamics), so the known value must come out.
#include "sigel/sim/fitness.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::LoadInline;

constexpr const char* kBody = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <body name="torso" pos="0 0 0.2">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05"/>
      <body pos="0.1 0 0">
        <joint name="a" type="hinge" axis="0 1 0"/>
        <geom type="sphere" size="0.02"/>
      </body>
      <body pos="-0.1 0 0">
        <joint name="b" type="hinge" axis="0 1 0"/>
        <geom type="sphere" size="0.02"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

struct Pose {
  double x, y, z;
};

struct Scripted {
  double fitness;
  EndReason reason;
  long steps;
};

// moves the torso along path(t) for `duration` s; `loads` sets the two hinges' forces
Scripted Script(FitnessDef def, double duration, const std::function<Pose(double)>& path,
                const std::function<void(mjData&)>& loads = nullptr) {
  const ModelPtr m = LoadInline(kBody);
  const DataPtr d = MakeData(*m);
  const int torso = mj_name2id(m.get(), mjOBJ_BODY, "torso");
  auto place = [&](double t) {
    const Pose p = path(t);
    d->time = t;
    d->qpos[0] = p.x;
    d->qpos[1] = p.y;
    d->qpos[2] = p.z;
    mj_kinematics(m.get(), d.get());
    if (loads) loads(*d);
  };
  const auto steps = std::lround(duration / m->opt.timestep);
  place(0.0);
  FitnessMeter meter;
  meter.Start(def, *m, *d, torso, steps);
  long k = 0;
  bool going = true;
  while (going && k < steps) {
    ++k;
    place(static_cast<double>(k) * m->opt.timestep);
    going = meter.Observe(*m, *d);
  }
  return {meter.Finish(*d, duration, true), meter.stop_reason(), k};
}

FitnessDef Def(FitnessFunction f, double band = 0.5) {
  FitnessDef def;
  def.function = f;
  def.height_band = band;
  return def;
}

// 0.1 m/s along x at constant height
Pose Straight(double t) { return {0.1 * t, 0.0, 0.2}; }
// out along x for 5 s, back for 5 s
Pose OutAndBack(double t) { return {t < 5.0 ? 0.1 * t : 0.1 * (10.0 - t), 0.0, 0.2}; }
// a 3-4-5 diagonal: 0.5 m in 10 s
Pose Diagonal(double t) { return {0.03 * t, 0.04 * t, 0.2}; }

TEST(Fitness, NiceWalkingIsStartToEndDistanceOverTime) {
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking), 10.0, Straight).fitness, 0.1, 1e-12);
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking), 10.0, Diagonal).fitness, 0.05, 1e-12);
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking), 10.0, OutAndBack).fitness, 0.0, 1e-12);
  // sinking is no progress: the distance is measured on the ground plane
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking), 10.0,
                     [](double t) {
                       return Pose{0, 0, 0.2 - 0.01 * t};
                     })
                  .fitness,
              0.0, 1e-12);
}

TEST(Fitness, NiceWalkingIsZeroAndStopsOnceTheHeightBandIsLeft) {
  auto jump = [](double t) { return Pose{0.1 * t, 0.0, t < 2.999 ? 0.2 : 0.75}; };
  const Scripted r = Script(Def(FitnessFunction::kNiceWalking), 10.0, jump);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.reason, EndReason::kHeightBand);
  EXPECT_EQ(r.steps, 1500);  // stopped at the first step outside, t = 3 s
  // inside a band of 0.6 m the same jump is fine
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking, 0.6), 10.0, jump).fitness, 0.1, 1e-12);
}

TEST(Fitness, DistanceHasNoHeightRule) {
  const Scripted r = Script(Def(FitnessFunction::kDistance), 10.0, [](double t) {
    return Pose{0.1 * t, 0, t < 3 ? 0.2 : 5.0};
  });
  EXPECT_NEAR(r.fitness, 0.1, 1e-12);
  EXPECT_EQ(r.reason, EndReason::kDuration);
}

TEST(Fitness, RealSpeedIsPathLengthOverTime) {
  // 1 m walked in 10 s, although it ends where it started
  EXPECT_NEAR(Script(Def(FitnessFunction::kRealSpeed), 10.0, OutAndBack).fitness, 0.1, 1e-9);
  EXPECT_NEAR(Script(Def(FitnessFunction::kRealSpeed), 10.0, Straight).fitness, 0.1, 1e-9);
  // a circle of radius 0.1 in 10 s, sampled every 0.5 s: 20 chords of a 20-gon
  auto circle = [](double t) {
    const double a = 2.0 * std::acos(-1.0) * t / 10.0;
    return Pose{0.1 * std::cos(a) - 0.1, 0.1 * std::sin(a), 0.2};
  };
  const double chords = 20 * 2 * 0.1 * std::sin(std::acos(-1.0) / 20);
  EXPECT_NEAR(Script(Def(FitnessFunction::kRealSpeed), 10.0, circle).fitness, chords / 10.0, 1e-9);
}

TEST(Fitness, ForceDividesSpeedByTheUnevennessOfJointLoads) {
  // loads 1 and 3 N m: mean 2, sum of deviations 2 -> f = v / (1 + 2)
  auto uneven = [](mjData& d) {
    d.qfrc_actuator[6] = 1.0;
    d.qfrc_actuator[7] = -3.0;
  };
  EXPECT_NEAR(Script(Def(FitnessFunction::kForce), 10.0, Straight, uneven).fitness, 0.1 / 3.0, 1e-12);
  auto even = [](mjData& d) {
    d.qfrc_actuator[6] = 2.0;
    d.qfrc_actuator[7] = 2.0;
  };
  EXPECT_NEAR(Script(Def(FitnessFunction::kForce), 10.0, Straight, even).fitness, 0.1, 1e-12);
  // and the height rule of nice_walking
  EXPECT_EQ(Script(
                Def(FitnessFunction::kForce), 10.0,
                [](double t) {
                  return Pose{0.1 * t, 0, t < 3 ? 0.2 : 1.0};
                },
                even)
                .fitness,
            0.0);
}

TEST(Fitness, AdaptiveWeighsSpeedByHeightAndStopsWhenFallen) {
  // constant height: h = 50 samples of z0 over 5000 / 100 + 2 = 52 nominal ones
  EXPECT_NEAR(Script(Def(FitnessFunction::kAdaptive), 10.0, Straight).fitness, 100.0 * 0.1 * 50.0 / 52.0, 1e-9);
  // half the height: half the score
  auto low = [](double t) { return Pose{0.1 * t, 0.0, t == 0.0 ? 0.2 : 0.15}; };
  EXPECT_NEAR(Script(Def(FitnessFunction::kAdaptive), 10.0, low).fitness, 100.0 * 0.1 * 50.0 * 0.75 / 52.0, 1e-9);
  // falls below half the start height at 4 s: stops at the next sample
  auto fall = [](double t) { return Pose{0.1 * t, 0.0, t < 3.999 ? 0.2 : 0.05}; };
  const Scripted r = Script(Def(FitnessFunction::kAdaptive), 10.0, fall);
  EXPECT_EQ(r.reason, EndReason::kFell);
  EXPECT_EQ(r.steps, 2000);
  // at the stop: 0.4 m in a nominal 10 s; 19 samples at 0.2 and one at 0.05
  EXPECT_NEAR(r.fitness, 100.0 * 0.04 * (19 * 0.2 + 0.05) / 52.0 / 0.2, 1e-9);
}

TEST(Fitness, NiceWalkingStopsBelowTheBandToo) {
  // sinks 0.15 m at 2 s: outside a band of 0.1, inside one of 0.2
  auto sink = [](double t) { return Pose{0.1 * t, 0.0, t < 1.999 ? 0.2 : 0.05}; };
  const Scripted r = Script(Def(FitnessFunction::kNiceWalking, 0.1), 10.0, sink);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.reason, EndReason::kHeightBand);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking, 0.2), 10.0, sink).fitness, 0.1, 1e-12);
  // the band is measured from the start height, not from zero
  auto high = [](double t) { return Pose{0.1 * t, 0.0, 0.2 + 0.04 * t}; };  // ends 0.4 m above the start
  EXPECT_EQ(Script(Def(FitnessFunction::kNiceWalking, 0.3), 10.0, high).reason, EndReason::kHeightBand);
  EXPECT_NEAR(Script(Def(FitnessFunction::kNiceWalking, 0.45), 10.0, high).fitness, 0.1, 1e-12);
}

TEST(Fitness, RealSpeedCountsThePartOfThePathAfterTheLastSample) {
  // 10.3 s: 20 samples every 0.5 s, then 0.3 s more; 1.03 m in all
  EXPECT_NEAR(Script(Def(FitnessFunction::kRealSpeed), 10.3, Straight).fitness, 0.1, 1e-9);
  // the last piece goes back: path 1.0 + 0.03 m, end-to-end 0.97 m
  auto back = [](double t) { return Pose{t <= 10.0 ? 0.1 * t : 1.0 - 0.1 * (t - 10.0), 0.0, 0.2}; };
  EXPECT_NEAR(Script(Def(FitnessFunction::kRealSpeed), 10.3, back).fitness, 1.03 / 10.3, 1e-9);
  EXPECT_NEAR(Script(Def(FitnessFunction::kDistance), 10.3, back).fitness, 0.97 / 10.3, 1e-9);
}

TEST(Fitness, AdaptiveHeightIsCappedAtTheStartHeight) {
  // above the start height counts as the start height: the same score as staying level
  auto rising = [](double t) { return Pose{0.1 * t, 0.0, 0.2 + 0.03 * t}; };
  EXPECT_NEAR(Script(Def(FitnessFunction::kAdaptive), 10.0, rising).fitness, 100.0 * 0.1 * 50.0 / 52.0, 1e-9);
  // 0.3 m before 5 s, 0.12 m from then on: 24 samples capped at 0.2, 26 at 0.12
  auto high_then_low = [](double t) { return Pose{0.1 * t, 0.0, t == 0.0 ? 0.2 : (t < 4.999 ? 0.3 : 0.12)}; };
  const Scripted r = Script(Def(FitnessFunction::kAdaptive), 10.0, high_then_low);
  EXPECT_EQ(r.reason, EndReason::kDuration);
  EXPECT_NEAR(r.fitness, 100.0 * 0.1 * (24 * 0.2 + 26 * 0.12) / 52.0 / 0.2, 1e-9);
}

TEST(Fitness, AdaptiveCountsHeightsAtOrBelowTheFloorAsZero) {
  // drops through the floor at 4 s: that sample adds nothing and ends the episode
  auto through = [](double t) { return Pose{0.1 * t, 0.0, t < 3.999 ? 0.2 : -0.05}; };
  const Scripted r = Script(Def(FitnessFunction::kAdaptive), 10.0, through);
  EXPECT_EQ(r.reason, EndReason::kFell);
  EXPECT_EQ(r.steps, 2000);
  EXPECT_NEAR(r.fitness, 100.0 * 0.04 * (19 * 0.2) / 52.0 / 0.2, 1e-9);
  // a sample between half the start height and the start height lowers the score but goes on
  auto dip = [](double t) { return Pose{0.1 * t, 0.0, t > 3.999 && t < 4.001 ? 0.12 : 0.2}; };
  const Scripted d = Script(Def(FitnessFunction::kAdaptive), 10.0, dip);
  EXPECT_EQ(d.reason, EndReason::kDuration);
  EXPECT_NEAR(d.fitness, 100.0 * 0.1 * (49 * 0.2 + 0.12) / 52.0 / 0.2, 1e-9);
}

TEST(Fitness, AdaptiveScoresZeroForATorsoStartingAtOrBelowTheFloor) {
  auto floor = [](double t) { return Pose{0.1 * t, 0.0, 0.0}; };
  EXPECT_EQ(Script(Def(FitnessFunction::kAdaptive), 1.0, floor).fitness, 0.0);
}

TEST(Fitness, ForceWithoutJointsIsSpeed) {
  // no hinge or slide joint carries load: no unevenness
  const ModelPtr m = LoadInline(R"(
<mujoco>
  <worldbody>
    <body name="torso" pos="0 0 0.2"><freejoint/><geom type="box" size="0.1 0.1 0.05"/></body>
  </worldbody>
</mujoco>)");
  const DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  FitnessMeter meter;
  meter.Start(Def(FitnessFunction::kForce), *m, *d, 1, 10);
  d->qpos[0] = 0.5;
  mj_kinematics(m.get(), d.get());
  EXPECT_TRUE(meter.Observe(*m, *d));
  EXPECT_NEAR(meter.Finish(*d, 10.0, true), 0.05, 1e-12);
}

TEST(Fitness, ANonPositiveDurationScoresZero) {
  const ModelPtr m = LoadInline(kBody);
  for (FitnessFunction f : {FitnessFunction::kNiceWalking, FitnessFunction::kDistance, FitnessFunction::kRealSpeed,
                            FitnessFunction::kForce, FitnessFunction::kAdaptive}) {
    const DataPtr d = MakeData(*m);
    mj_kinematics(m.get(), d.get());
    FitnessMeter meter;
    meter.Start(Def(f), *m, *d, 1, 0);
    d->qpos[0] = 0.5;  // moved, so that only the duration rule gives 0
    mj_kinematics(m.get(), d.get());
    EXPECT_EQ(meter.Finish(*d, 0.0, true), 0.0) << FitnessName(f);
    EXPECT_EQ(meter.Finish(*d, -1.0, true), 0.0) << FitnessName(f);
  }
}

TEST(Fitness, InvalidStateScoresZero) {
  const ModelPtr m = LoadInline(kBody);
  const DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  FitnessMeter meter;
  meter.Start(Def(FitnessFunction::kDistance), *m, *d, 1, 10);
  EXPECT_EQ(meter.Finish(*d, 10.0, false), 0.0);
}

TEST(Fitness, NamesRoundTripAndUnknownNamesAreErrors) {
  for (FitnessFunction f : kFitnessFunctions.values) EXPECT_EQ(ParseFitnessName(FitnessName(f)), f);
  try {
    ParseFitnessName("fastest");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fitness.function = \"fastest\""), std::string::npos);
  }
}

}  // namespace
}  // namespace sigel::sim
