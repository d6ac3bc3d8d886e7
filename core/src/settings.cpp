// The settings file: TOML through toml++ (exceptions as the library is built; toml::parse_error is caught
// here and becomes an Error). Sections: [helpers] messages and edit distance, [reader] typed, range-checked
// reads that remember which keys they were asked for, [schema] the keys of each table, [api].
#include "krajina/core/settings.h"

#include "krajina/core/file_io.h"
#include "krajina/core/materials.h"
#include "krajina/core/sky.h"
#include "krajina/core/sun.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

namespace krajina {
namespace {

// [helpers] ------------------------------------------------------------------------------------------------

std::string_view describeType(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string where(std::string_view file, const toml::source_region& region) {
  return fmt::format("{}:{}:{}", file, region.begin.line, region.begin.column);
}

// Levenshtein distance; keys are short, so the O(|a|·|b|) table is a few hundred bytes.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The closest known name, if it is close enough to be a typo (at most 2 edits, and fewer than half the name).
std::optional<std::string_view> closest(std::string_view name, const std::vector<std::string_view>& known) {
  std::optional<std::string_view> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view candidate : known) {
    const std::size_t distance = editDistance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  if (best && best_distance <= 2 && 2 * best_distance < std::max(name.size(), best->size())) return best;
  return std::nullopt;
}

// Shortest text that reads back as the same double (fmt's default).
std::string formatNumber(double value) {
  return fmt::format("{}", value);
}

// An allowed interval of a floating-point setting; every bound is optional, NaN and infinities never pass.
struct Range {
  std::optional<double> min;
  std::optional<double> max;
  bool min_open = false;
  bool max_open = false;

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (min && (min_open ? v <= *min : v < *min)) return false;
    if (max && (max_open ? v >= *max : v > *max)) return false;
    return true;
  }
  // What an allowed value is: "a value in (1, 179)", "a value > 0", "a finite number".
  std::string describe() const {
    if (min && max) {
      return fmt::format("a value in {}{}, {}{}", min_open ? '(' : '[', formatNumber(*min),
                         formatNumber(*max), max_open ? ')' : ']');
    }
    if (min) return fmt::format("a value {} {}", min_open ? ">" : ">=", formatNumber(*min));
    if (max) return fmt::format("a value {} {}", max_open ? "<" : "<=", formatNumber(*max));
    return "a finite number";
  }
};

Range anyFinite() {
  return {};
}
Range atLeast(double min) {
  return {min, std::nullopt, false, false};
}
Range above(double min) {
  return {min, std::nullopt, true, false};
}
Range closed(double min, double max) {
  return {min, max, false, false};
}
Range open(double min, double max) {
  return {min, max, true, true};
}
Range halfOpen(double min, double max) {
  return {min, max, false, true};
}

// [reader] -------------------------------------------------------------------------------------------------

struct Warning {
  toml::source_position position;
  std::string message;
};

// State shared by all tables of one file: the first error wins; warnings are sorted by position at the end.
class Reader {
 public:
  explicit Reader(std::string_view file) : file_(file) {}

  std::string_view file() const { return file_; }
  bool failed() const { return error_.has_value(); }
  const Error& error() const { return *error_; }

  void fail(const toml::source_region& region, std::string_view key, std::string_view what) {
    if (!error_) error_ = Error{fmt::format("{}: {}: {}", where(file_, region), key, what)};
  }
  void failType(const toml::node& node, std::string_view key, std::string_view expected) {
    fail(node.source(), key, fmt::format("expected {}, got {}", expected, describeType(node.type())));
  }

  void warnUnknown(const toml::key& key, std::string_view prefix,
                   const std::vector<std::string_view>& known) {
    const std::string name =
        prefix.empty() ? std::string(key.str()) : fmt::format("{}.{}", prefix, key.str());
    std::string message = fmt::format("{}: unknown key '{}'", where(file_, key.source()), name);
    if (const auto suggestion = closest(key.str(), known)) {
      message += prefix.empty() ? fmt::format(" (did you mean '{}'?)", *suggestion)
                                : fmt::format(" (did you mean '{}.{}'?)", prefix, *suggestion);
    }
    warnings_.push_back({key.source().begin, std::move(message)});
  }

  void appendWarningsTo(std::vector<std::string>& out) {
    std::stable_sort(warnings_.begin(), warnings_.end(), [](const Warning& a, const Warning& b) {
      return std::pair(a.position.line, a.position.column) < std::pair(b.position.line, b.position.column);
    });
    for (Warning& w : warnings_) out.push_back(std::move(w.message));
  }

 private:
  std::string_view file_;
  std::optional<Error> error_;
  std::vector<Warning> warnings_;
};

// One [table]: each read names a key, which makes it known; finish() warns about the keys nobody asked for.
// A missing table reads as empty, so every key keeps its default.
class TableReader {
 public:
  TableReader(Reader& reader, std::string_view name, const toml::table* table)
      : reader_(reader), name_(name), table_(table) {}

  void readInt(std::string_view key, int& out, int min, int max) {
    std::int64_t value = 0;
    if (readInteger(key, value, min, max)) out = int(value);
  }

  void readUint64(std::string_view key, std::uint64_t& out) {
    std::int64_t value = 0;
    if (readInteger(key, value, 0, std::numeric_limits<std::int64_t>::max())) out = std::uint64_t(value);
  }

  void readBool(std::string_view key, bool& out) {
    const toml::node* node = find(key);
    if (!node) return;
    if (const auto* v = node->as_boolean()) {
      out = v->get();
    } else {
      reader_.failType(*node, fullName(key), "a boolean");
    }
  }

  void readString(std::string_view key, std::string& out, bool allow_empty) {
    const toml::node* node = find(key);
    if (!node) return;
    const auto* v = node->as_string();
    if (!v) return reader_.failType(*node, fullName(key), "a string");
    if (!allow_empty && v->get().empty()) {
      return reader_.fail(node->source(), fullName(key), "expected a non-empty string");
    }
    out = v->get();
  }

  // A string that must be one of `choices` (core/sky.h's names and the like).
  void readChoice(std::string_view key, std::string& out, std::span<const std::string_view> choices) {
    const toml::node* node = find(key);
    if (!node) return;
    const auto* v = node->as_string();
    if (!v) return reader_.failType(*node, fullName(key), "a string");
    if (std::find(choices.begin(), choices.end(), v->get()) == choices.end()) {
      std::string list;
      for (std::string_view c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
      return reader_.fail(node->source(), fullName(key),
                          fmt::format("expected one of {}, got '{}'", list, v->get()));
    }
    out = v->get();
  }

  // An ISO 8601 date-time with its UTC offset (sun.h parseDateTime); kept as written.
  void readDateTime(std::string_view key, std::string& out) {
    const toml::node* node = find(key);
    if (!node) return;
    const auto* v = node->as_string();
    if (!v) return reader_.failType(*node, fullName(key), "a string");
    if (auto parsed = parseDateTime(v->get()); !parsed)
      return reader_.fail(node->source(), fullName(key), parsed.error().message);
    out = v->get();
  }

  // A sub-table of non-empty strings whose keys must be among `names`; the value for names[k] goes to out[k].
  template <std::size_t N>
  void readStringTable(std::string_view key, std::array<std::string, N>& out,
                       const std::array<std::string_view, N>& names) {
    const toml::node* node = find(key);
    if (!node) return;
    const auto* table = node->as_table();
    if (!table) return reader_.failType(*node, fullName(key), "a table");
    for (const auto& [name, value] : *table) {
      const std::string full = fmt::format("{}.{}", fullName(key), name.str());
      const auto at = std::find(names.begin(), names.end(), name.str());
      if (at == names.end()) {
        std::string list;
        for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
        return reader_.fail(name.source(), full, fmt::format("unknown layer; the layers are {}", list));
      }
      const auto* v = value.as_string();
      if (!v) return reader_.failType(value, full, "a string (a directory or an albedo file)");
      if (v->get().empty()) return reader_.fail(value.source(), full, "expected a non-empty path");
      out[std::size_t(at - names.begin())] = v->get();
    }
  }

  // An error about a key already read (a check across keys), at its value; at the table when it is absent.
  void failKey(std::string_view key, std::string_view what) {
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    reader_.fail(node     ? node->source()
                 : table_ ? table_->source()
                          : toml::source_region{},
                 fullName(key), what);
  }

  template <typename Float>
  void readFloat(std::string_view key, Float& out, const Range& range) {
    const toml::node* node = find(key);
    if (!node) return;
    if (auto value = number(*node, fullName(key), range)) {
      const Float converted = Float(*value);
      if (!std::isfinite(converted)) {
        return reader_.fail(node->source(), fullName(key),
                            fmt::format("{} does not fit a 32-bit float", formatNumber(*value)));
      }
      out = converted;
    }
  }

  template <typename Float>
  void readOptionalFloat(std::string_view key, std::optional<Float>& out, const Range& range) {
    if (!find(key)) return;  // absent: stays unset
    Float value{};
    readFloat(key, value, range);
    if (!reader_.failed()) out = value;
  }

  void readVec3(std::string_view key, std::optional<glm::dvec3>& out) {
    const toml::node* node = find(key);
    if (!node) return;
    const std::string name = fullName(key);
    const auto* array = node->as_array();
    if (!array) return reader_.failType(*node, name, "an array of 3 numbers");
    if (array->size() != 3) {
      return reader_.fail(node->source(), name,
                          fmt::format("expected an array of 3 numbers, got {} elements", array->size()));
    }
    glm::dvec3 v{};
    for (int i = 0; i < 3; ++i) {
      const auto value = number(*array->get(std::size_t(i)), fmt::format("{}[{}]", name, i), anyFinite());
      if (!value) return;
      v[i] = *value;
    }
    out = v;
  }

  // Whether the table names `key` (read or not).
  bool has(std::string_view key) { return find(key) != nullptr; }

  // Warns about every key of this table that no read asked for.
  void finish() {
    if (!table_) return;
    for (const auto& [key, node] : *table_) {
      if (std::find(known_.begin(), known_.end(), key.str()) == known_.end()) {
        reader_.warnUnknown(key, name_, known_);
      }
    }
  }

 private:
  std::string fullName(std::string_view key) const { return fmt::format("{}.{}", name_, key); }

  const toml::node* find(std::string_view key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
    if (!table_ || reader_.failed()) return nullptr;
    return table_->get(key);
  }

  bool readInteger(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max) {
    const toml::node* node = find(key);
    if (!node) return false;
    const auto* v = node->as_integer();
    if (!v) {
      reader_.failType(*node, fullName(key), "an integer");
      return false;
    }
    if (v->get() < min || v->get() > max) {
      reader_.fail(node->source(), fullName(key),
                   fmt::format("expected an integer in [{}, {}], got {}", min, max, v->get()));
      return false;
    }
    out = v->get();
    return true;
  }

  // An integer or a float, checked against range.
  std::optional<double> number(const toml::node& node, std::string_view name, const Range& range) {
    double value = 0.0;
    if (const auto* i = node.as_integer()) {
      value = double(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      value = f->get();
    } else {
      reader_.failType(node, name, "a number");
      return std::nullopt;
    }
    if (!range.contains(value)) {
      reader_.fail(node.source(), name,
                   fmt::format("expected {}, got {}", range.describe(), formatNumber(value)));
      return std::nullopt;
    }
    return value;
  }

  Reader& reader_;
  std::string_view name_;
  const toml::table* table_;
  std::vector<std::string_view> known_;  // the key names are literals in the schema below
};

// [schema] -------------------------------------------------------------------------------------------------

void readWindow(TableReader& t, Settings::Window& w) {
  t.readInt("width", w.width, 1, 16384);
  t.readInt("height", w.height, 1, 16384);
  t.readBool("vsync", w.vsync);
  t.readInt("fps_limit", w.fps_limit, 0, 1000);
  t.readBool("fullscreen", w.fullscreen);
}

void readSky(TableReader& t, Settings::Sky& s) {
  t.readInt("detail", s.detail, 3, 4096);
  t.readInt("rings", s.rings, 1, 1024);
  t.readChoice("model", s.model, skyModelNames());
  t.readChoice("tier", s.tier, skyTierNames());
  t.readChoice("sun_shape", s.sun_shape, sunShapeNames());
  t.readFloat("sun_size_deg", s.sun_size_deg, closed(0.001, 30.0));
  t.readBool("aerial_perspective", s.aerial_perspective);
  t.readFloat("exposure", s.exposure, closed(1e-6, 1e6));
  t.readBool("auto_exposure", s.auto_exposure);
}

void readTerrain(TableReader& t, Settings::Terrain& s) {
  t.readString("source", s.source, /*allow_empty=*/true);
  t.readInt("generator_size", s.generator_size, 17, 16385);
  t.readUint64("seed", s.seed);
  t.readOptionalFloat("spacing_m", s.spacing_m, above(0.0));
  t.readFloat("height_scale", s.height_scale, above(0.0));
  t.readFloat("height_range_m", s.height_range_m, above(0.0));
  t.readString("method", s.method, /*allow_empty=*/false);
  t.readFloat("error_px", s.error_px, above(0.0));
}

void readCamera(TableReader& t, Settings::Camera& c) {
  t.readVec3("position", c.position);
  t.readFloat("yaw_deg", c.yaw_deg, anyFinite());
  t.readFloat("pitch_deg", c.pitch_deg, closed(-90.0, 90.0));
  t.readFloat("fov_deg", c.fov_deg, open(1.0, 179.0));
  t.readFloat("eye_height_m", c.eye_height_m, atLeast(0.0));
  t.readFloat("speed_mps", c.speed_mps, above(0.0));
}

void readTime(TableReader& t, Settings::Time& s) {
  t.readFloat("start_hour", s.start_hour, halfOpen(0.0, 24.0));
  t.readFloat("speed", s.speed, anyFinite());
}

void readSun(TableReader& t, Settings::Sun& s) {
  t.readChoice("model", s.model, sunModelNames());
  t.readFloat("azimuth_deg", s.azimuth_deg, anyFinite());
  t.readFloat("elevation_deg", s.elevation_deg, closed(-90.0, 90.0));
  t.readDateTime("date", s.date);
  t.readFloat("latitude_deg", s.latitude_deg, closed(-90.0, 90.0));
  t.readFloat("longitude_deg", s.longitude_deg, closed(-180.0, 180.0));
  t.readFloat("altitude_m", s.altitude_m, closed(-1000.0, 9000.0));
  s.site_given = s.site_given || t.has("latitude_deg") || t.has("longitude_deg");
  // What the keys allow one by one a model may still refuse (SPA's years -2000..6000): the source's own
  // check, under its model and under SPA's (the viewer's day cycle may switch to the real sun), reported at
  // the key behind the field it names ("time..." is the date).
  Result<SunSource> source = sunSource(s);
  if (!source) return;  // only after an error above, which is reported already
  for (const SunModel model : {source->model, SunModel::Spa}) {
    source->model = model;
    if (auto st = validateSunSource(*source); !st) {
      const std::string& message = st.error().message;
      const std::string field = message.substr(0, message.find_first_of(" .:"));
      return t.failKey(field == "time" ? "date" : field, message);
    }
  }
}

void readLighting(TableReader& t, Settings::Lighting& l) {
  t.readChoice("shadows", l.shadows, Settings::Lighting::kShadowsNames);
  t.readBool("ambient_occlusion", l.ambient_occlusion);
  t.readChoice("model", l.model, Settings::Lighting::kModelNames);
}

void readMaterials(TableReader& t, Settings::Materials& m) {
  t.readChoice("mode", m.mode, kMaterialModeNames);
  t.readOptionalFloat("snow_line_m", m.snow_line_m, anyFinite());
  t.readOptionalFloat("tree_line_m", m.tree_line_m, anyFinite());
  t.readUint64("seed", m.seed);
  t.readInt("layer_size", m.layer_size, 16, 4096);
  if (m.layer_size & (m.layer_size - 1)) t.failKey("layer_size", "expected a power of two");
  t.readFloat("splat_near_m", m.splat_near_m, atLeast(0.0));
  t.readFloat("splat_far_m", m.splat_far_m, atLeast(0.0));
  if (m.splat_far_m <= m.splat_near_m) t.failKey("splat_far_m", "expected more than splat_near_m");
  t.readChoice("splat_cache", m.splat_cache, Settings::Materials::kSplatCacheNames);
  t.readStringTable("layers", m.layers, kMaterialLayerNames);
  t.readString("splat_map", m.splat_map, false);
  t.readString("splat_map_2", m.splat_map_2, false);
  t.readString("control_map", m.control_map, false);
  if (!m.splat_map_2.empty() && m.splat_map.empty())
    t.failKey("splat_map_2", "needs splat_map (layers 0-3) beside it");
  if (!m.control_map.empty() && !m.splat_map.empty())
    t.failKey("control_map", "expected either control_map or splat_map, not both");
}

void readFog(TableReader& t, Settings::Fog& f) {
  t.readOptionalFloat("density", f.density, atLeast(0.0));
}

// Reads one top-level table (absent = all defaults) with its schema function.
template <typename Section, typename ReadFn>
void readTable(Reader& reader, const toml::table& root, std::string_view name, Section& section,
               ReadFn read) {
  const toml::table* table = nullptr;
  if (const toml::node* node = root.get(name)) {
    table = node->as_table();
    if (!table) return reader.failType(*node, name, "a table");
  }
  TableReader t(reader, name, table);
  read(t, section);
  t.finish();
}

}  // namespace

// [api] ----------------------------------------------------------------------------------------------------

Result<Settings> parseSettings(std::string_view toml_text, std::string_view source_name,
                               std::vector<std::string>& warnings) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    return Error{fmt::format("{}: {}", where(source_name, e.source()), e.description())};
  }

  Settings settings;
  Reader reader(source_name);
  readTable(reader, root, "window", settings.window, readWindow);
  readTable(reader, root, "sky", settings.sky, readSky);
  readTable(reader, root, "terrain", settings.terrain, readTerrain);
  readTable(reader, root, "camera", settings.camera, readCamera);
  readTable(reader, root, "time", settings.time, readTime);
  readTable(reader, root, "sun", settings.sun, readSun);
  readTable(reader, root, "lighting", settings.lighting, readLighting);
  readTable(reader, root, "fog", settings.fog, readFog);
  readTable(reader, root, "materials", settings.materials, readMaterials);
  if (reader.failed()) return reader.error();

  const std::vector<std::string_view> tables = {"window", "sky",      "terrain", "camera",   "time",
                                                "sun",    "lighting", "fog",     "materials"};
  for (const auto& [key, node] : root) {
    if (std::find(tables.begin(), tables.end(), key.str()) == tables.end())
      reader.warnUnknown(key, "", tables);
  }
  reader.appendWarningsTo(warnings);
  return settings;
}

Result<SunSource> sunSource(const Settings::Sun& sun) {
  SunSource source;
  const std::optional<SunModel> model = parseSunModel(sun.model);
  if (!model) return Error{fmt::format("sun.model: unknown model '{}'", sun.model)};
  source.model = *model;
  auto time = parseDateTime(sun.date);
  if (!time) return Error{"sun.date: " + time.error().message};
  source.time = *time;
  source.azimuth_deg = sun.azimuth_deg;
  source.elevation_deg = sun.elevation_deg;
  source.latitude_deg = sun.latitude_deg;
  source.longitude_deg = sun.longitude_deg;
  source.altitude_m = sun.altitude_m;
  return source;
}

Result<Settings> loadSettings(const std::string& path, std::vector<std::string>& warnings) {
  // A settings file is small: 16 MiB is far beyond any real one and keeps /dev/zero or a FIFO from being read
  // forever.
  auto text = readSmallTextFile(path, std::size_t(16) << 20, "settings file");
  if (!text) return text.error();
  return parseSettings(*text, path, warnings);
}

}  // namespace krajina
