// Scenes and scene time (SPEC §3, §4), after the thesis's engine: several scenes may be loaded, one is active
// and switched by an event; each scene holds its objects, its time and its events.
//
// The frame loop (SPEC §4: input, logic, motion, draw, then the events raised during the frame) is
// SceneManager::frame(): the caller has read input; the active scene advances its time, runs its objects'
// logic, then their motion; the caller's draw callback renders it; then the events raised during the frame
// are delivered. Delivering after the frame means logic and drawing always see one consistent state, and an
// event raised while delivering waits for the next frame, so events cannot loop within a frame.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/result.h"

namespace krajina {

// The scene's clock: whole milliseconds since midnight of day 0 (SPEC §3: millisecond precision), advanced by
// each frame's real duration times a speed multiplier. The part of a millisecond a frame adds beyond whole
// milliseconds is carried (in nanoseconds, an integer, so the sum does not drift): 1000 frames of 0.4 ms at
// speed 1 advance exactly 400 ms, not 0.
class SceneTime {
 public:
  static constexpr std::int64_t kDayMs = 24 * 60 * 60 * 1000;

  SceneTime() = default;
  // Precondition: start_hour and speed finite. start_hour may lie outside [0, 24) (e.g. 30 = day 1, 06:00).
  explicit SceneTime(double start_hour, double speed = 1.0);

  // Precondition: frame_seconds >= 0 and finite; |frame_seconds × speed| below ~290 years.
  void advance(double frame_seconds);

  // Scene seconds per real second: 0 stops the clock, 1000 runs a day in ~86 s, negative runs backwards.
  double speed() const { return speed_; }
  void setSpeed(double speed);  // precondition: finite

  std::int64_t milliseconds() const { return ms_; }  // since midnight of day 0; negative before it
  std::int64_t millisecondOfDay() const;             // [0, kDayMs)
  double timeOfDayHours() const;                     // [0, 24), wraps at midnight
  std::int64_t dayIndex() const;                     // 0 on the first day, -1 on the day before

 private:
  std::int64_t ms_ = 0;
  std::int64_t carried_ns_ = 0;  // the fraction of a millisecond not yet counted, [0, 1e6)
  double speed_ = 1.0;
};

// Asks the SceneManager to make another scene active from the next frame.
struct SwitchSceneEvent {
  std::string scene;
};
// Anything else: delivered to the handlers that the raising scene subscribed to `name`.
struct NamedEvent {
  std::string name;    // e.g. "camera.landed"
  std::string object;  // the object it concerns, if any
};
using Event = std::variant<SwitchSceneEvent, NamedEvent>;

class Scene;

// An object is a name plus the parts it has (the thesis composes objects of graphics, physics and logic
// parts). The renderer finds the objects it draws by name; core knows only the parts below.
struct SceneObject {
  std::string name;
  glm::dvec3 position_m{0.0};
  // Motion part: position_m moves by velocity × the frame's real duration (not scene time, so a fast day
  // cycle does not speed the camera up).
  std::optional<glm::dvec3> velocity_mps;
  // Logic part: runs once a frame, before motion; may change this object, raise events, read the scene time.
  std::function<void(SceneObject& self, Scene& scene, double frame_seconds)> logic;
};

class Scene {
 public:
  explicit Scene(std::string name, SceneTime time = SceneTime());

  const std::string& name() const { return name_; }
  SceneTime& time() { return time_; }
  const SceneTime& time() const { return time_; }

  // Precondition: no object of that name yet, and not called from a logic part (it would invalidate the
  // loop).
  SceneObject& add(SceneObject object);
  SceneObject* find(std::string_view name);
  const SceneObject* find(std::string_view name) const;
  std::span<const SceneObject> objects() const { return objects_; }

  // Queues an event; it is delivered after the frame (see the top of this file).
  void raise(Event event) { pending_.push_back(std::move(event)); }
  std::size_t pendingEventCount() const { return pending_.size(); }

  using Handler = std::function<void(Scene& scene, const NamedEvent& event)>;
  void subscribe(std::string event_name, Handler handler);

  // The scene's part of a frame: advance the time, run every logic part, then every motion part.
  void update(double frame_seconds);
  // The events raised since the last call, oldest first; the queue starts empty again.
  std::vector<Event> takeEvents();
  // Calls the handlers subscribed to event.name, in the order they subscribed.
  void deliver(const NamedEvent& event);

 private:
  std::string name_;
  SceneTime time_;
  std::vector<SceneObject> objects_;
  std::vector<Event> pending_;
  std::vector<std::pair<std::string, Handler>> handlers_;
  bool updating_ = false;
};

class SceneManager {
 public:
  // The first scene added becomes active. Precondition: no scene of that name yet. The returned reference
  // stays valid for the manager's life.
  Scene& add(Scene scene);
  Scene* find(std::string_view name);
  Scene& active();  // precondition: a scene was added
  std::size_t size() const { return scenes_.size(); }

  // One frame of the active scene: update, draw (the caller's renderer; may be empty), then the events raised
  // during the frame: a SwitchSceneEvent makes its scene active for the next frame (only the active scene's
  // time runs), a NamedEvent goes to the handlers of the scene that raised it. A switch to a scene that is
  // not loaded is an Error, returned after the other events were delivered.
  Status frame(double frame_seconds, const std::function<void(const Scene&)>& draw = {});

 private:
  std::vector<std::unique_ptr<Scene>> scenes_;
  Scene* active_ = nullptr;
};

}  // namespace krajina
