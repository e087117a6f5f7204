// Every enumeration's X-table: each value's name parses back to it, and the names are pinned,
// since experiment files, the store, the API and printed results spell them.
#include "sigel/common/enum_table.h"

#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "sigel/config/experiment_keys.h"
#include "sigel/config/toml_document.h"
#include "sigel/evo/individual.h"
#include "sigel/render/camera_path.h"
#include "sigel/render/video_writer.h"
#include "sigel/server/served_experiment.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"

namespace sigel {
namespace {

// every value through Name and Parse and back; then the names in table order
template <class Table>
std::string RoundTrip(const Table& table) {
  for (const auto value : table.values) {
    EXPECT_EQ(table.Parse(table.Name(value)), value) << table.Name(value);
  }
  EXPECT_FALSE(table.Parse("no such name").has_value());
  return table.Join("|");
}

TEST(EnumTable, EveryValueRoundTripsThroughItsName) {
  EXPECT_EQ(RoundTrip(sim::kFitnessFunctions), "nice_walking|distance|real_speed|force|adaptive");
  EXPECT_EQ(RoundTrip(sim::kEndReasons), "duration|height_band|fell|non_finite|mujoco_warning|mujoco_error|wall_time");
  EXPECT_EQ(RoundTrip(sim::kAddedActuators), "torque|position");
  EXPECT_EQ(RoundTrip(evo::kOrigins), "random|import|reproduction|mutation|crossover");
  EXPECT_EQ(RoundTrip(server::kStatuses), "new|running|stopped|finished");
  EXPECT_EQ(RoundTrip(config::kKeyTypes), "string|integer|number|boolean|string_list|weights|durations");
  EXPECT_EQ(RoundTrip(vm::kCompats), "none|sigel-1.3");
  EXPECT_EQ(RoundTrip(config::kTomlKinds), "a string|an integer|a float|a boolean|a date-time|an array|a table");
  EXPECT_EQ(RoundTrip(render::kCameraModes), "track|fixed");
  EXPECT_EQ(RoundTrip(render::kVideoFormats), "mp4|gif|png");
}

TEST(EnumTable, NameFunctionsReadTheTables) {
  EXPECT_EQ(sim::FitnessName(sim::FitnessFunction::kRealSpeed), "real_speed");
  EXPECT_EQ(sim::EndReasonName(sim::EndReason::kWallTime), "wall_time");
  EXPECT_EQ(sim::AddedActuatorsName(sim::AddedActuators::kPosition), "position");
  EXPECT_EQ(evo::OriginName(evo::Origin::kImport), "import");
  EXPECT_EQ(server::StatusName(server::Status::kStopped), "stopped");
  EXPECT_EQ(config::KeyTypeName(config::KeyType::kStringList), "string_list");
  EXPECT_EQ(vm::CompatName(vm::Compat::kSigel13), "sigel-1.3");
  EXPECT_EQ(vm::ParseCompat("sigel-1.3"), vm::Compat::kSigel13);
  EXPECT_EQ(config::TomlKindName(config::TomlKind::kDatetime), "a date-time");
  EXPECT_EQ(render::CameraModeName(render::CameraMode::kFixed), "fixed");
  EXPECT_EQ(render::VideoFormatName(render::VideoFormat::kGif), "gif");
}

TEST(EnumTable, JoinsListsAndNamesAValueOutsideTheTable) {
  EXPECT_EQ(sim::kFitnessFunctions.Join(", ", " or "), "nice_walking, distance, real_speed, force or adaptive");
  EXPECT_EQ(vm::kCompats.Join(", ", " or "), "none or sigel-1.3");
  EXPECT_EQ(sim::kAddedActuators.Join(", "), "torque, position");
  EXPECT_EQ(sim::EndReasonName(static_cast<sim::EndReason>(99)), "?");  // e.g. a corrupt wire value
  static_assert(sim::kFitnessFunctions.values.size() == 5);
  static_assert(sim::kFitnessFunctions.Parse("force") == sim::FitnessFunction::kForce);
}

}  // namespace
}  // namespace sigel
