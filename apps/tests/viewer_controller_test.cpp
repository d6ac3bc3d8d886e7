// The viewer's controller on the CPU: every key of the table pressed, and what it must do.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "viewer_controller.h"
#include "viewer_keys.h"

namespace krajina::app {
namespace {

constexpr double kDt = 0.1;      // s
constexpr double kSpeed = 50.0;  // m/s

// 65² samples 10 m apart, a plane rising 0.05 m a metre eastwards and 0.1 southwards: bilinear sampling
// reads it exactly, so ground heights below are hand-computed.
double planeHeight(double x_m, double z_m) {
  return 100.0 + 0.05 * x_m + 0.1 * z_m;
}

class ViewerControllerTest : public ::testing::Test {
 protected:
  ViewerControllerTest() : field_(65, 65, 10.0f) {
    for (int j = 0; j < 65; ++j)
      for (int i = 0; i < 65; ++i) field_.at(i, j) = float(planeHeight(10.0 * i, 10.0 * j));
    field_.updateRange();
    home_.position_m = {320.0, 300.0, 320.0};  // well above the ground (148 m there)
    home_.yaw_deg = 0.0;                       // north: forward is −z, right is +x
    home_.pitch_deg = 0.0;
  }

  ViewerController make() const {
    ViewerConfig config;
    config.home = home_;
    config.eye_height_m = 1.8;
    ViewerState state;
    state.camera = home_;
    state.speed_mps = kSpeed;
    return ViewerController(field_, config, state);
  }

  static ViewerInput pressing(Key k) {
    ViewerInput in;
    in.press(k);
    return in;
  }
  static ViewerInput holding(std::initializer_list<Key> keys) {
    ViewerInput in;
    for (Key k : keys) in.hold(k);
    return in;
  }

  Heightfield field_;
  Camera home_;
};

void expectAt(const ViewerController& c, double x, double y, double z) {
  EXPECT_NEAR(c.state().camera.position_m.x, x, 1e-9);
  EXPECT_NEAR(c.state().camera.position_m.y, y, 1e-9);
  EXPECT_NEAR(c.state().camera.position_m.z, z, 1e-9);
}

// The on/off modes, in one array: a key must flip exactly the one it names.
std::array<bool, 8> modes(const ViewerState& s) {
  return {s.walk,       s.looking,        s.wireframe,      s.panel,
          s.freeze_lod, s.color_by_level, s.quit_requested, s.screenshot_requested};
}
int changedModes(const ViewerState& before, const ViewerState& after) {
  const auto a = modes(before), b = modes(after);
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// Every row of the key table, pressed (and held) for one frame from the same start. The switch has no
// default: a new action without a check here fails to compile.
TEST_F(ViewerControllerTest, EveryKeyOfTheTableDoesWhatItSays) {
  for (const ViewerControl& control : kViewerControls) {
    SCOPED_TRACE(std::string(control.input));
    ViewerController c = make();
    const ViewerState before = c.state();
    ViewerInput in = pressing(control.key);
    switch (control.action) {
      case ViewerAction::Look:
        in.look_dx_px = 100.0;
        in.look_dy_px = -40.0;
        c.update(in, kDt);
        EXPECT_TRUE(c.state().looking);
        EXPECT_NEAR(c.state().camera.yaw_deg, 15.0, 1e-9);   // 0.15° a pixel, right turns east
        EXPECT_NEAR(c.state().camera.pitch_deg, 6.0, 1e-9);  // up the screen looks up
        break;
      case ViewerAction::ChangeSpeed:
        in.wheel_notches = 1.0;
        c.update(in, kDt);
        EXPECT_DOUBLE_EQ(c.state().speed_mps, kSpeed * 1.25);
        break;
      case ViewerAction::MoveForward:
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0, 320.0 - kSpeed * kDt);
        break;
      case ViewerAction::MoveLeft:
        c.update(in, kDt);
        expectAt(c, 320.0 - kSpeed * kDt, 300.0, 320.0);
        break;
      case ViewerAction::MoveBack:
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0, 320.0 + kSpeed * kDt);
        break;
      case ViewerAction::MoveRight:
        c.update(in, kDt);
        expectAt(c, 320.0 + kSpeed * kDt, 300.0, 320.0);
        break;
      case ViewerAction::MoveDown:
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0 - kSpeed * kDt, 320.0);
        break;
      case ViewerAction::MoveUp:
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0 + kSpeed * kDt, 320.0);
        break;
      case ViewerAction::Faster:
        in.hold(Key::W);
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0, 320.0 - 5.0 * kSpeed * kDt);
        break;
      case ViewerAction::Slower:
        in.hold(Key::W);
        c.update(in, kDt);
        expectAt(c, 320.0, 300.0, 320.0 - 0.2 * kSpeed * kDt);
        break;
      case ViewerAction::ToggleWalk:
        c.update(in, kDt);
        EXPECT_TRUE(c.state().walk);
        expectAt(c, 320.0, planeHeight(320.0, 320.0) + 1.8, 320.0);
        break;
      case ViewerAction::ResetView:
        c.update(holding({Key::W, Key::D}), 1.0);
        c.state().camera.turn(40.0, -20.0);
        ASSERT_NE(c.state().camera.position_m, home_.position_m);
        c.update(in, kDt);
        EXPECT_EQ(c.state().camera.position_m, home_.position_m);
        EXPECT_EQ(c.state().camera.yaw_deg, home_.yaw_deg);
        EXPECT_EQ(c.state().camera.pitch_deg, home_.pitch_deg);
        break;
      case ViewerAction::TogglePanel:
      case ViewerAction::ToggleWireframe:
      case ViewerAction::ToggleColorByLevel:
      case ViewerAction::ToggleFreezeLod: {
        bool ViewerState::*const mode =
            control.action == ViewerAction::TogglePanel          ? &ViewerState::panel
            : control.action == ViewerAction::ToggleWireframe    ? &ViewerState::wireframe
            : control.action == ViewerAction::ToggleColorByLevel ? &ViewerState::color_by_level
                                                                 : &ViewerState::freeze_lod;
        c.update(in, kDt);
        EXPECT_NE(c.state().*mode, before.*mode);  // the panel starts shown, the others off
        EXPECT_EQ(changedModes(before, c.state()), 1);
        break;
      }
      case ViewerAction::Screenshot:
        c.update(in, kDt);
        EXPECT_TRUE(c.state().screenshot_requested);
        EXPECT_EQ(changedModes(before, c.state()), 1);
        c.update(ViewerInput{}, kDt);
        EXPECT_FALSE(c.state().screenshot_requested);  // one frame only
        break;
      case ViewerAction::Quit:
        c.update(in, kDt);
        EXPECT_TRUE(c.state().quit_requested);
        EXPECT_EQ(changedModes(before, c.state()), 1);
        c.update(ViewerInput{}, kDt);
        EXPECT_TRUE(c.state().quit_requested);  // stays
        break;
    }
  }
}

TEST_F(ViewerControllerTest, RebaseKeepsTheWorldPositionAndReadsTheNewField) {
  ViewerController c = make();
  // The streamed window moved 100 m east and 50 m south: the same place is now at (220, 270) in it, and
  // the new field (the plane shifted with it) gives the same ground there.
  Heightfield moved(65, 65, 10.0f);
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i) moved.at(i, j) = float(planeHeight(10.0 * i + 100.0, 10.0 * j + 50.0));
  moved.updateRange();
  const double ground = c.groundHeight_m();
  c.rebase(moved, {100.0, 50.0});
  expectAt(c, 220.0, 300.0, 270.0);
  EXPECT_NEAR(c.groundHeight_m(), ground, 1e-3);
  c.update(pressing(Key::R), kDt);  // home moved with it
  expectAt(c, 220.0, 300.0, 270.0);
}

TEST_F(ViewerControllerTest, NoInputChangesNothing) {
  ViewerController c = make();
  const ViewerState before = c.state();
  c.update(ViewerInput{}, kDt);
  EXPECT_EQ(changedModes(before, c.state()), 0);
  EXPECT_EQ(c.state().camera.position_m, before.camera.position_m);
  EXPECT_EQ(c.state().speed_mps, before.speed_mps);
}

TEST_F(ViewerControllerTest, ToggleKeysActOnThePressNotWhileHeld) {
  ViewerController c = make();
  c.update(pressing(Key::F3), kDt);
  c.update(holding({Key::F3}), kDt);  // still down the next frame: no second toggle
  c.update(holding({Key::F3}), kDt);
  EXPECT_TRUE(c.state().color_by_level);
  c.update(pressing(Key::F3), kDt);
  EXPECT_FALSE(c.state().color_by_level);
  c.update(pressing(Key::F4), kDt);
  c.update(holding({Key::F4}), kDt);
  EXPECT_TRUE(c.state().freeze_lod);
  c.update(pressing(Key::F4), kDt);
  EXPECT_FALSE(c.state().freeze_lod);
}

TEST_F(ViewerControllerTest, MovementKeysActWhileHeldNotOnThePressAlone) {
  ViewerController c = make();
  ViewerInput tapped;
  tapped.pressed.set(std::size_t(Key::W));  // down and up again within the frame
  c.update(tapped, kDt);
  expectAt(c, 320.0, 300.0, 320.0);
  for (int i = 0; i < 10; ++i) c.update(holding({Key::W}), kDt);
  expectAt(c, 320.0, 300.0, 320.0 - 10 * kSpeed * kDt);
}

TEST_F(ViewerControllerTest, DiagonalIsNotFaster) {
  ViewerController c = make();
  c.update(holding({Key::W, Key::D}), kDt);
  const double d = kSpeed * kDt / std::sqrt(2.0);
  expectAt(c, 320.0 + d, 300.0, 320.0 - d);
  ViewerController still = make();
  still.update(holding({Key::W, Key::S, Key::A, Key::D}), kDt);  // opposite keys cancel
  expectAt(still, 320.0, 300.0, 320.0);
}

TEST_F(ViewerControllerTest, ShiftAndCtrlMultiply) {
  ViewerController c = make();
  c.update(holding({Key::W, Key::Shift, Key::Ctrl}), kDt);
  expectAt(c, 320.0, 300.0, 320.0 - 5.0 * 0.2 * kSpeed * kDt);
  EXPECT_EQ(c.state().speed_mps, kSpeed);  // the modifiers do not change the set speed
}

TEST_F(ViewerControllerTest, ForwardFollowsTheView) {
  ViewerController c = make();
  c.state().camera.yaw_deg = 90.0;  // east
  c.state().camera.pitch_deg = 30.0;
  c.update(holding({Key::W}), kDt);
  const double step = kSpeed * kDt;
  expectAt(c, 320.0 + step * std::cos(std::numbers::pi / 6), 300.0 + step * 0.5, 320.0);
}

TEST_F(ViewerControllerTest, WheelScalesTheSpeedWithinItsLimits) {
  ViewerController c = make();
  ViewerInput in;
  in.wheel_notches = 2.0;
  c.update(in, kDt);
  EXPECT_DOUBLE_EQ(c.state().speed_mps, kSpeed * 1.25 * 1.25);
  in.wheel_notches = -2.0;
  c.update(in, kDt);
  EXPECT_NEAR(c.state().speed_mps, kSpeed, 1e-12);
  in.wheel_notches = 100.0;
  c.update(in, kDt);
  EXPECT_EQ(c.state().speed_mps, 20000.0);
  in.wheel_notches = -200.0;
  c.update(in, kDt);
  EXPECT_EQ(c.state().speed_mps, 0.5);
}

TEST_F(ViewerControllerTest, LookNeedsTheRightButton) {
  ViewerController c = make();
  ViewerInput moved;
  moved.look_dx_px = 50.0;
  c.update(moved, kDt);  // not looking: the mouse moves over the window
  EXPECT_EQ(c.state().camera.yaw_deg, 0.0);
  ViewerInput down = pressing(Key::MouseRight);
  c.update(down, kDt);
  EXPECT_TRUE(c.state().looking);
  ViewerInput drag = holding({Key::MouseRight});
  drag.look_dx_px = 20.0;
  drag.look_dy_px = 10000.0;  // far down: pitch stops at −89°
  c.update(drag, kDt);
  EXPECT_NEAR(c.state().camera.yaw_deg, 3.0, 1e-9);
  EXPECT_NEAR(c.state().camera.pitch_deg, -89.0, 1e-9);
  ViewerInput up;
  up.release(Key::MouseRight);
  c.update(up, kDt);
  EXPECT_FALSE(c.state().looking);
  c.update(moved, kDt);
  EXPECT_NEAR(c.state().camera.yaw_deg, 3.0, 1e-9);
}

TEST_F(ViewerControllerTest, ClickAndReleaseWithinOneFrameStillTurns) {
  ViewerController c = make();
  ViewerInput in = pressing(Key::MouseRight);
  in.release(Key::MouseRight);
  in.look_dx_px = -100.0;
  c.update(in, kDt);
  EXPECT_NEAR(c.state().camera.yaw_deg, 345.0, 1e-9);  // wrapped to [0, 360)
  EXPECT_FALSE(c.state().looking);
}

TEST_F(ViewerControllerTest, WalkKeepsEyeHeightOverTheGround) {
  ViewerController c = make();
  c.update(pressing(Key::G), kDt);
  c.state().camera.pitch_deg = -30.0;  // looking down: walking still goes level
  for (int i = 0; i < 10; ++i) c.update(holding({Key::W}), kDt);
  const double z = 320.0 - 10 * kSpeed * kDt;
  expectAt(c, 320.0, planeHeight(320.0, z) + 1.8, z);
  c.update(holding({Key::E}), kDt);  // up and down do nothing while walking
  c.update(holding({Key::Q}), kDt);
  expectAt(c, 320.0, planeHeight(320.0, z) + 1.8, z);
  c.update(holding({Key::D, Key::Shift}), kDt);  // uphill eastwards
  expectAt(c, 320.0 + 5 * kSpeed * kDt, planeHeight(320.0 + 5 * kSpeed * kDt, z) + 1.8, z);
  c.update(pressing(Key::G), kDt);  // flying again: stays where it was
  EXPECT_FALSE(c.state().walk);
  expectAt(c, 320.0 + 5 * kSpeed * kDt, planeHeight(320.0 + 5 * kSpeed * kDt, z) + 1.8, z);
}

TEST_F(ViewerControllerTest, FlyingNeverGoesBelowTheGround) {
  ViewerController c = make();
  for (int i = 0; i < 100; ++i) c.update(holding({Key::Q, Key::Shift}), kDt);
  expectAt(c, 320.0, planeHeight(320.0, 320.0) + 0.5, 320.0);
  c.state().camera.pitch_deg = -60.0;  // diving forward into the slope
  c.update(holding({Key::W}), kDt);
  const double z = 320.0 - kSpeed * kDt * 0.5;
  expectAt(c, 320.0, planeHeight(320.0, z) + 0.5, z);
}

TEST_F(ViewerControllerTest, ALongFrameMovesAsFarAsAQuarterSecond) {
  ViewerController c = make();
  c.update(holding({Key::W}), 10.0);  // a stall
  expectAt(c, 320.0, 300.0, 320.0 - kSpeed * 0.25);
  ViewerController z = make();
  z.update(holding({Key::W}), 0.0);
  expectAt(z, 320.0, 300.0, 320.0);
}

TEST_F(ViewerControllerTest, ClosingTheWindowQuits) {
  ViewerController c = make();
  ViewerInput in;
  in.close_window = true;
  c.update(in, kDt);
  EXPECT_TRUE(c.state().quit_requested);
}

// [Day cycle] ----------------------------------------------------------------------------------------------

TEST(ViewerDayCycleTest, ManualIsTheGivenAngles) {
  SunSource source;
  source.azimuth_deg = 200.0;
  source.elevation_deg = 20.0;
  std::string error = "stale";
  const SunState sun = dayCycleSun(source, 15.0, &error);
  EXPECT_NEAR(sun.azimuth_deg, 200.0, 1e-9);
  EXPECT_NEAR(sun.elevation_deg, 20.0, 1e-9);
  EXPECT_TRUE(error.empty());
}

TEST(ViewerDayCycleTest, ThesisCircleRunsOnTheSceneClockAndTheManualAnglesFollow) {
  SunSource source;
  source.model = SunModel::Thesis;
  const SunState noon = dayCycleSun(source, 12.0);
  EXPECT_NEAR(noon.elevation_deg, source.thesis.culmination_elevation_deg, 1e-3);
  EXPECT_NEAR(noon.azimuth_deg, 180.0, 1e-3);  // south
  const SunState six = dayCycleSun(source, 6.0);
  EXPECT_NEAR(six.elevation_deg, 0.0, 1e-3);
  EXPECT_NEAR(six.azimuth_deg, 90.0, 1e-3);  // east
  // Switching back to manual keeps the sun where the cycle left it.
  EXPECT_NEAR(source.azimuth_deg, 90.0, 1e-3);
  EXPECT_NEAR(source.elevation_deg, 0.0, 1e-3);
  source.model = SunModel::Manual;
  EXPECT_NEAR(dayCycleSun(source, 12.0).azimuth_deg, 90.0, 1e-3);
}

TEST(ViewerDayCycleTest, SpaFollowsTheTimeOfDay) {
  SunSource source;  // Brno, 21 June 2026, UTC+2
  source.model = SunModel::Spa;
  const SunState morning = dayCycleSun(source, 8.0), noon = dayCycleSun(source, 13.2);
  const SunState midnight = dayCycleSun(source, 0.5);
  EXPECT_LT(morning.azimuth_deg, 180.0);
  EXPECT_GT(noon.elevation_deg, 60.0);  // 90 − 49.2 + 23.4 ≈ 64° at midsummer
  EXPECT_LT(noon.elevation_deg, 65.0);
  EXPECT_LT(morning.elevation_deg, noon.elevation_deg);
  EXPECT_LT(midnight.elevation_deg, 0.0);
}

TEST(ViewerDayCycleTest, AnInvalidDateFallsBackToTheManualAnglesAndSaysWhy) {
  SunSource source;
  source.model = SunModel::Spa;
  source.azimuth_deg = 123.0;
  source.elevation_deg = 12.0;
  source.time.month = 2;
  source.time.day = 31;  // the panel's day slider allows it
  std::string error;
  const SunState sun = dayCycleSun(source, 12.0, &error);
  EXPECT_NEAR(sun.azimuth_deg, 123.0, 1e-9);
  EXPECT_NEAR(sun.elevation_deg, 12.0, 1e-9);
  EXPECT_NE(error.find("31"), std::string::npos) << error;
}

// [Key table] ----------------------------------------------------------------------------------------------

TEST(ViewerKeysTest, MarkdownHasOneRowPerControl) {
  const std::string md = viewerControlsMarkdown();
  std::istringstream lines(md);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), kViewerControls.size() + 2);
  EXPECT_EQ(rows[0], "| input | action |");
  EXPECT_EQ(rows[1], "|---|---|");
  for (std::size_t i = 0; i < kViewerControls.size(); ++i) {
    const ViewerControl& c = kViewerControls[i];
    EXPECT_EQ(rows[i + 2], "| " + std::string(c.input) + " | " + std::string(c.description) + " |");
    // A '|' inside a cell would split it; an empty cell documents nothing.
    EXPECT_EQ(c.input.find('|'), std::string_view::npos) << c.input;
    EXPECT_EQ(c.description.find('|'), std::string_view::npos) << c.input;
    EXPECT_FALSE(c.input.empty());
    EXPECT_FALSE(c.description.empty());
  }
  EXPECT_EQ(md.back(), '\n');
}

TEST(ViewerKeysTest, TheBugsKeysAreInTheTable) {
  // F3 and F4 were documented and did nothing (issue 11): they must stay bound to their actions.
  const auto bound = [](Key k, ViewerAction a) {
    for (const ViewerControl& c : kViewerControls)
      if (c.key == k) return c.action == a;
    return false;
  };
  EXPECT_TRUE(bound(Key::F3, ViewerAction::ToggleColorByLevel));
  EXPECT_TRUE(bound(Key::F4, ViewerAction::ToggleFreezeLod));
}

}  // namespace
}  // namespace krajina::app
