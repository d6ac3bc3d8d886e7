#include "krajina/core/scene.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace krajina {
namespace {

// [SceneTime] ----------------------------------------------------------------------------------------------

TEST(SceneTimeTest, StartsAtTheStartHour) {
  const SceneTime time(10.5);
  EXPECT_EQ(time.milliseconds(), 10 * 3'600'000 + 1'800'000);
  EXPECT_DOUBLE_EQ(time.timeOfDayHours(), 10.5);
  EXPECT_EQ(time.dayIndex(), 0);
  EXPECT_DOUBLE_EQ(time.speed(), 1.0);
}

TEST(SceneTimeTest, SpeedOneAdvancesByTheFrameDuration) {
  SceneTime time(0.0, 1.0);
  time.advance(1.5);
  EXPECT_EQ(time.milliseconds(), 1500);
  time.advance(0.016);
  EXPECT_EQ(time.milliseconds(), 1516);
}

TEST(SceneTimeTest, SpeedZeroStopsTheClock) {
  SceneTime time(12.0, 0.0);
  for (int i = 0; i < 100; ++i) time.advance(0.1);
  EXPECT_EQ(time.milliseconds(), 12 * 3'600'000);
}

TEST(SceneTimeTest, SpeedThousandRunsFast) {
  SceneTime time(0.0);
  time.setSpeed(1000.0);
  time.advance(0.016);
  EXPECT_EQ(time.milliseconds(), 16'000);
  for (int i = 0; i < 60 * 86; ++i) time.advance(1.0 / 60.0);  // 86 real seconds ≈ one scene day
  EXPECT_EQ(time.dayIndex(), 0);
  time.advance(0.5);
  EXPECT_EQ(time.dayIndex(), 1);
}

TEST(SceneTimeTest, NegativeSpeedRunsBackwardsAcrossMidnight) {
  SceneTime time(0.0, -1.0);
  time.advance(0.25);
  EXPECT_EQ(time.milliseconds(), -250);
  EXPECT_EQ(time.dayIndex(), -1);
  EXPECT_EQ(time.millisecondOfDay(), SceneTime::kDayMs - 250);
  EXPECT_NEAR(time.timeOfDayHours(), 24.0 - 0.25 / 3600.0, 1e-12);
}

TEST(SceneTimeTest, SubMillisecondFramesAccumulateExactly) {
  SceneTime forwards(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) forwards.advance(0.0004);
  EXPECT_EQ(forwards.milliseconds(), 400);  // would be 0 if each 0.4 ms were truncated

  SceneTime backwards(0.0, -1.0);
  for (int i = 0; i < 1000; ++i) backwards.advance(0.0004);
  EXPECT_EQ(backwards.milliseconds(), -400);

  SceneTime slow(0.0, 0.001);  // 1/60 s frames at 0.001: 1/60 ms each
  for (int i = 0; i < 60 * 5; ++i) slow.advance(1.0 / 60.0);
  EXPECT_EQ(slow.milliseconds(), 5);
}

TEST(SceneTimeTest, TimeOfDayWrapsAt24Hours) {
  SceneTime time(23.5);
  time.advance(3600.0);
  EXPECT_EQ(time.dayIndex(), 1);
  EXPECT_DOUBLE_EQ(time.timeOfDayHours(), 0.5);
  EXPECT_EQ(time.milliseconds(), SceneTime::kDayMs + 1'800'000);

  const SceneTime late(30.0);  // a start hour past 24 is day 1, 06:00
  EXPECT_EQ(late.dayIndex(), 1);
  EXPECT_DOUBLE_EQ(late.timeOfDayHours(), 6.0);
}

// [Scene] --------------------------------------------------------------------------------------------------

TEST(SceneTest, FrameRunsTimeThenLogicThenMotion) {
  Scene scene("valley", SceneTime(0.0, 1000.0));
  std::int64_t time_seen_by_logic = -1;
  SceneObject camera;
  camera.name = "camera";
  camera.velocity_mps = glm::dvec3(0.0);
  camera.logic = [&](SceneObject& self, Scene& s, double) {
    time_seen_by_logic = s.time().milliseconds();
    self.velocity_mps = glm::dvec3(10.0, 0.0, 0.0);  // logic runs before motion, so this applies this frame
  };
  scene.add(std::move(camera));
  scene.add(SceneObject{"terrain", glm::dvec3(0.0), std::nullopt, {}});

  scene.update(0.5);
  EXPECT_EQ(time_seen_by_logic, 500'000);  // time advanced first, by real time × speed
  ASSERT_NE(scene.find("camera"), nullptr);
  EXPECT_EQ(scene.find("camera")->position_m, glm::dvec3(5.0, 0.0, 0.0));  // real seconds, not scene seconds
  EXPECT_EQ(scene.find("terrain")->position_m, glm::dvec3(0.0));
  EXPECT_EQ(scene.find("sky"), nullptr);
  EXPECT_EQ(scene.objects().size(), 2u);
}

TEST(SceneTest, EventsAreDeliveredAfterTheFrame) {
  SceneManager manager;
  Scene& scene = manager.add(Scene("valley"));
  std::vector<std::string> log;
  SceneObject walker;
  walker.name = "walker";
  walker.velocity_mps = glm::dvec3(0.0, -1.0, 0.0);
  walker.logic = [&](SceneObject& self, Scene& s, double) {
    log.push_back("logic");
    s.raise(NamedEvent{"walker.moved", self.name});
  };
  scene.add(std::move(walker));
  scene.subscribe("walker.moved", [&](Scene& s, const NamedEvent& e) {
    log.push_back("event " + e.object + " y=" + std::to_string(int(s.find(e.object)->position_m.y)));
  });
  scene.subscribe("other", [&](Scene&, const NamedEvent&) { log.push_back("wrong handler"); });

  ASSERT_TRUE(manager
                  .frame(1.0,
                         [&](const Scene& s) {
                           log.push_back("draw pending=" + std::to_string(s.pendingEventCount()));
                         })
                  .ok());
  // Logic raised it, draw saw it still queued, and the handler saw the state after motion.
  EXPECT_EQ(log, (std::vector<std::string>{"logic", "draw pending=1", "event walker y=-1"}));
  EXPECT_EQ(scene.pendingEventCount(), 0u);
}

TEST(SceneTest, EventRaisedWhileDeliveringWaitsForTheNextFrame) {
  SceneManager manager;
  Scene& scene = manager.add(Scene("valley"));
  int pings = 0;
  scene.subscribe("ping", [&](Scene& s, const NamedEvent&) {
    ++pings;
    s.raise(NamedEvent{"ping", ""});  // would loop forever if delivered in the same frame
  });
  scene.raise(NamedEvent{"ping", ""});
  ASSERT_TRUE(manager.frame(0.01).ok());
  EXPECT_EQ(pings, 1);
  EXPECT_EQ(scene.pendingEventCount(), 1u);
  ASSERT_TRUE(manager.frame(0.01).ok());
  EXPECT_EQ(pings, 2);
}

TEST(SceneTest, SwitchEventChangesTheActiveSceneAfterTheFrame) {
  SceneManager manager;
  Scene& menu = manager.add(Scene("menu", SceneTime(0.0)));
  Scene& valley = manager.add(Scene("valley", SceneTime(10.0)));
  EXPECT_EQ(&manager.active(), &menu);  // the first added
  EXPECT_EQ(manager.size(), 2u);

  std::vector<std::string> drawn;
  const auto draw = [&](const Scene& s) {
    drawn.push_back(s.name());
  };
  menu.raise(SwitchSceneEvent{"valley"});
  ASSERT_TRUE(manager.frame(1.0, draw).ok());
  EXPECT_EQ(drawn, (std::vector<std::string>{"menu"}));  // the switch waited for the end of the frame
  EXPECT_EQ(&manager.active(), &valley);
  EXPECT_EQ(valley.time().milliseconds(), 10 * 3'600'000);  // an inactive scene's time stands still

  ASSERT_TRUE(manager.frame(1.0, draw).ok());
  EXPECT_EQ(drawn, (std::vector<std::string>{"menu", "valley"}));
  EXPECT_EQ(valley.time().milliseconds(), 10 * 3'600'000 + 1000);
  EXPECT_EQ(menu.time().milliseconds(), 1000);
}

TEST(SceneTest, SwitchToUnknownSceneIsAnError) {
  SceneManager manager;
  Scene& valley = manager.add(Scene("valley"));
  int delivered = 0;
  valley.subscribe("after", [&](Scene&, const NamedEvent&) { ++delivered; });
  valley.raise(SwitchSceneEvent{"mountains"});
  valley.raise(NamedEvent{"after", ""});
  const Status status = manager.frame(0.1);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().message, "scene 'valley': switch to scene 'mountains', which is not loaded");
  EXPECT_EQ(delivered, 1);  // the rest of the frame's events were still delivered
  EXPECT_EQ(&manager.active(), &valley);
}

}  // namespace
}  // namespace krajina
