// Scene time, scenes and the scene manager; see scene.h for the frame order.
#include "krajina/core/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>

namespace krajina {
namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;

// Division and remainder rounding towards −∞, so that time before midnight of day 0 still has a time of day
// in [0, 24 h) and a sub-millisecond carry in [0, 1 ms).
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}
std::int64_t floorMod(std::int64_t a, std::int64_t b) {
  return a - floorDiv(a, b) * b;
}

}  // namespace

// [SceneTime] ----------------------------------------------------------------------------------------------

SceneTime::SceneTime(double start_hour, double speed) : speed_(speed) {
  assert(std::isfinite(start_hour) && std::isfinite(speed));
  ms_ = std::llround(start_hour * 3'600'000.0);
}

void SceneTime::setSpeed(double speed) {
  assert(std::isfinite(speed));
  speed_ = speed;
}

void SceneTime::advance(double frame_seconds) {
  assert(std::isfinite(frame_seconds) && frame_seconds >= 0.0);
  // Rounded to whole nanoseconds before summing: a frame's nanoseconds are exact integers from then on, so
  // thousands of frames add up to exactly what they should (0.0004 s is 400000.00000000006 ns as a double).
  const double delta_ns = frame_seconds * speed_ * 1e9;
  assert(std::abs(delta_ns) < 9e18);
  const std::int64_t total_ns = carried_ns_ + std::llround(delta_ns);
  ms_ += floorDiv(total_ns, kNsPerMs);
  carried_ns_ = floorMod(total_ns, kNsPerMs);
}

std::int64_t SceneTime::millisecondOfDay() const {
  return floorMod(ms_, kDayMs);
}
double SceneTime::timeOfDayHours() const {
  return double(millisecondOfDay()) / 3'600'000.0;
}
std::int64_t SceneTime::dayIndex() const {
  return floorDiv(ms_, kDayMs);
}

// [Scene] --------------------------------------------------------------------------------------------------

Scene::Scene(std::string name, SceneTime time) : name_(std::move(name)), time_(time) {}

SceneObject& Scene::add(SceneObject object) {
  assert(!updating_ && "objects may not be added from a logic part");
  assert(find(object.name) == nullptr && "object names are unique within a scene");
  objects_.push_back(std::move(object));
  return objects_.back();
}

SceneObject* Scene::find(std::string_view name) {
  const auto it =
      std::find_if(objects_.begin(), objects_.end(), [&](const SceneObject& o) { return o.name == name; });
  return it == objects_.end() ? nullptr : &*it;
}

const SceneObject* Scene::find(std::string_view name) const {
  return const_cast<Scene*>(this)->find(name);
}

void Scene::subscribe(std::string event_name, Handler handler) {
  handlers_.emplace_back(std::move(event_name), std::move(handler));
}

void Scene::update(double frame_seconds) {
  time_.advance(frame_seconds);
  updating_ = true;
  for (SceneObject& object : objects_) {
    if (object.logic) object.logic(object, *this, frame_seconds);
  }
  updating_ = false;
  for (SceneObject& object : objects_) {
    if (object.velocity_mps) object.position_m += *object.velocity_mps * frame_seconds;
  }
}

std::vector<Event> Scene::takeEvents() {
  std::vector<Event> events;
  events.swap(pending_);
  return events;
}

void Scene::deliver(const NamedEvent& event) {
  // By index: a handler may subscribe further handlers, which then hear the next event, not this one.
  const std::size_t count = handlers_.size();
  for (std::size_t i = 0; i < count; ++i) {
    if (handlers_[i].first == event.name) handlers_[i].second(*this, event);
  }
}

// [SceneManager] -------------------------------------------------------------------------------------------

Scene& SceneManager::add(Scene scene) {
  assert(find(scene.name()) == nullptr && "scene names are unique");
  scenes_.push_back(std::make_unique<Scene>(std::move(scene)));
  if (!active_) active_ = scenes_.back().get();
  return *scenes_.back();
}

Scene* SceneManager::find(std::string_view name) {
  for (const std::unique_ptr<Scene>& scene : scenes_) {
    if (scene->name() == name) return scene.get();
  }
  return nullptr;
}

Scene& SceneManager::active() {
  assert(active_ && "add a scene first");
  return *active_;
}

Status SceneManager::frame(double frame_seconds, const std::function<void(const Scene&)>& draw) {
  Scene& scene = active();
  scene.update(frame_seconds);
  if (draw) draw(scene);

  std::optional<Error> error;
  for (Event& event : scene.takeEvents()) {
    if (const auto* to = std::get_if<SwitchSceneEvent>(&event)) {
      if (Scene* next = find(to->scene)) {
        active_ = next;
      } else if (!error) {
        error = Error{
            fmt::format("scene '{}': switch to scene '{}', which is not loaded", scene.name(), to->scene)};
      }
    } else {
      scene.deliver(std::get<NamedEvent>(event));
    }
  }
  if (error) return *error;
  return Ok{};
}

}  // namespace krajina
