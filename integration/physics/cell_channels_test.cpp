// The work cell's channel facts (bench/task cell_channels.h) agree with the
// channels a real world with the cell has, and the run's trace columns (that
// the CLI checks golden tolerances against) are those of a real run.
#include "faultbench/task/cell_channels.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/run/runner.h"
#include "faultbench/sim/work_cell.h"

namespace faultbench {
namespace {

TEST(CellChannels, AreTheChannelsOfAWorldWithTheCell) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.boxes = {Workbench()};
  config.q_initial = ReadyPose();
  World world(config);
  UnscrewingCell cell(world, CellParams{});
  std::vector<std::string> names;
  for (const ContactChannel& channel : world.channels()) names.push_back(channel.name);
  EXPECT_EQ(names, CellChannelNames(CellParams{}));
  // Every channel but the optional resting hand, in the full list's order.
  std::vector<std::string> always = CellChannelNames();
  always.pop_back();
  EXPECT_EQ(names, always);
  EXPECT_EQ(CellChannelNames().back(), "hand_plate");
}

TEST(CellChannels, AnEnabledRestingHandAddsChannelHandPlateLast) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.boxes = {Workbench()};
  config.q_initial = ReadyPose();
  World world(config);
  CellParams params;
  params.plate_hand.enabled = true;
  UnscrewingCell cell(world, params);
  std::vector<std::string> names;
  for (const ContactChannel& channel : world.channels()) names.push_back(channel.name);
  EXPECT_EQ(names, CellChannelNames(params));
  EXPECT_EQ(names, CellChannelNames());
  EXPECT_FALSE(cell.hand_on_plate());
}

TEST(CellChannels, ContactAreasArePalmAndBitTip) {
  CellParams cell;
  cell.hand_contact_area_cm2 = 7.5;
  const std::map<std::string, double> areas = ContactAreasCm2(cell);
  ASSERT_EQ(areas.size(), CellChannelNames().size());
  EXPECT_EQ(areas.at("human"), 7.5);
  // A 2.5 mm radius disc: π · 0.25² cm².
  for (const char* ch : {"bench", "plate", "head", "recess", "hand_plate"}) {
    EXPECT_NEAR(areas.at(ch), 0.19634954084936207, 1e-15) << ch;
  }
}

TEST(RunTraceColumns, AreTheColumnsOfARealRun) {
  const RunSettings settings;
  for (const std::string& name : BuiltinControllerNames()) {
    const auto controller = MakeController(name, nlohmann::json(), "t");
    const std::vector<std::string> columns = RunTraceColumns(*controller, settings);
    for (const std::string& ch : CellChannelNames(settings.cell)) {
      EXPECT_NE(std::find(columns.begin(), columns.end(), "f_" + ch + "_peak"), columns.end())
          << name << " " << ch;
    }
    for (const std::string& t : controller->TelemetryNames()) {
      EXPECT_NE(std::find(columns.begin(), columns.end(), "ctl_" + t), columns.end()) << name;
    }
    EXPECT_NE(std::find(columns.begin(), columns.end(), "screw_rise_m"), columns.end());
    // The same columns as a (short) run of the case writes.
    Scenario scenario;
    scenario.name = "short";
    scenario.duration_s = 0.002;
    ControllerEntry entry;
    entry.name = name;
    entry.strategy = FindBuiltinController(name)->strategy;
    const RunRecord record = RunCase(
        scenario, entry,
        [](const std::string& n, const nlohmann::json& p, const std::string& s) {
          return MakeController(n, p, s);
        },
        FaultRegistry{}, settings);
    EXPECT_EQ(record.outcome.trace.columns(), columns) << name;
  }
}

}  // namespace
}  // namespace faultbench
