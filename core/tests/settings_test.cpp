#include "krajina/core/settings.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "krajina/core/materials.h"

namespace krajina {
namespace {

Result<Settings> parse(std::string_view text, std::vector<std::string>& warnings) {
  return parseSettings(text, "test.toml", warnings);
}

std::string parseError(std::string_view text) {
  std::vector<std::string> warnings;
  Result<Settings> settings = parse(text, warnings);
  EXPECT_FALSE(settings.ok()) << text;
  return settings.ok() ? std::string() : settings.error().message;
}

TEST(SettingsTest, EmptyTextGivesDefaults) {
  std::vector<std::string> warnings;
  Result<Settings> settings = parse("", warnings);
  ASSERT_TRUE(settings.ok()) << settings.error().message;
  EXPECT_EQ(*settings, Settings{});
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(settings->window.width, 1280);
  EXPECT_EQ(settings->window.height, 720);
  EXPECT_EQ(settings->sky.detail, 32);
  EXPECT_EQ(settings->terrain.method, "reference");
  EXPECT_FALSE(settings->terrain.spacing_m.has_value());
  EXPECT_FALSE(settings->camera.position.has_value());
  EXPECT_DOUBLE_EQ(settings->time.start_hour, 10.0);
  EXPECT_FALSE(settings->fog.density.has_value());  // by the map's extent
}

TEST(SettingsTest, EveryKeyIsParsed) {
  const char* text = R"(
[window]
width = 1920
height = 1080
vsync = false
fps_limit = 30
fullscreen = true

[sky]
detail = 64
rings = 8
model = "thesis2"
tier = "pixel"
sun_shape = "disc"
sun_size_deg = 2.5
aerial_perspective = false
exposure = 3.5
auto_exposure = false

[terrain]
source = "data/alps.hgt"
generator_size = 513
seed = 42
spacing_m = 30
height_scale = 1.5
height_range_m = 2500.5
method = "cdlod"
error_px = 0.75

[camera]
position = [100, 200.5, -300]
yaw_deg = -45.5
pitch_deg = -10
fov_deg = 75
eye_height_m = 1.6
speed_mps = 12.5

[time]
start_hour = 18.25
speed = -60

[sun]
model = "spa"
azimuth_deg = 270
elevation_deg = -5.5
date = "2003-10-17T12:30:30-07:00"
latitude_deg = 39.742476
longitude_deg = -105.1786
altitude_m = 1830.14

[lighting]
shadows = "map"
ambient_occlusion = false

[fog]
density = 0.0002
)";
  std::vector<std::string> warnings;
  Result<Settings> s = parse(text, warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(s->window.width, 1920);
  EXPECT_EQ(s->window.height, 1080);
  EXPECT_FALSE(s->window.vsync);
  EXPECT_EQ(s->window.fps_limit, 30);
  EXPECT_TRUE(s->window.fullscreen);
  EXPECT_EQ(s->sky.detail, 64);
  EXPECT_EQ(s->sky.rings, 8);
  EXPECT_EQ(s->sky.model, "thesis2");
  EXPECT_EQ(s->sky.tier, "pixel");
  EXPECT_EQ(s->sky.sun_shape, "disc");
  EXPECT_EQ(s->sky.sun_size_deg, 2.5);
  EXPECT_FALSE(s->sky.aerial_perspective);
  EXPECT_EQ(s->sky.exposure, 3.5);
  EXPECT_FALSE(s->sky.auto_exposure);
  EXPECT_EQ(s->terrain.source, "data/alps.hgt");
  EXPECT_EQ(s->terrain.generator_size, 513);
  EXPECT_EQ(s->terrain.seed, 42u);
  ASSERT_TRUE(s->terrain.spacing_m.has_value());
  EXPECT_FLOAT_EQ(*s->terrain.spacing_m, 30.0f);  // an integer where a float is expected
  EXPECT_FLOAT_EQ(s->terrain.height_scale, 1.5f);
  EXPECT_FLOAT_EQ(s->terrain.height_range_m, 2500.5f);
  EXPECT_EQ(s->terrain.method, "cdlod");
  EXPECT_FLOAT_EQ(s->terrain.error_px, 0.75f);
  ASSERT_TRUE(s->camera.position.has_value());
  EXPECT_EQ(*s->camera.position, glm::dvec3(100.0, 200.5, -300.0));
  EXPECT_DOUBLE_EQ(s->camera.yaw_deg, -45.5);
  EXPECT_DOUBLE_EQ(s->camera.pitch_deg, -10.0);
  EXPECT_DOUBLE_EQ(s->camera.fov_deg, 75.0);
  EXPECT_DOUBLE_EQ(s->camera.eye_height_m, 1.6);
  EXPECT_DOUBLE_EQ(s->camera.speed_mps, 12.5);
  EXPECT_DOUBLE_EQ(s->time.start_hour, 18.25);
  EXPECT_DOUBLE_EQ(s->time.speed, -60.0);
  EXPECT_DOUBLE_EQ(s->sun.azimuth_deg, 270.0);
  EXPECT_DOUBLE_EQ(s->sun.elevation_deg, -5.5);
  EXPECT_EQ(s->sun.model, "spa");
  EXPECT_EQ(s->sun.date, "2003-10-17T12:30:30-07:00");
  EXPECT_DOUBLE_EQ(s->sun.latitude_deg, 39.742476);
  EXPECT_DOUBLE_EQ(s->sun.longitude_deg, -105.1786);
  EXPECT_DOUBLE_EQ(s->sun.altitude_m, 1830.14);
  EXPECT_TRUE(s->sun.site_given);
  EXPECT_EQ(s->lighting.shadows, "map");
  EXPECT_FALSE(s->lighting.ambient_occlusion);
  EXPECT_DOUBLE_EQ(s->fog.density.value_or(-1.0), 0.0002);

  const Result<SunSource> sun = sunSource(s->sun);
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  EXPECT_EQ(sun->model, SunModel::Spa);
  EXPECT_EQ(sun->time.year, 2003);
  EXPECT_EQ(sun->time.day, 17);
  EXPECT_EQ(sun->time.second, 30.0);
  EXPECT_EQ(sun->time.utc_offset_h, -7.0);
  EXPECT_EQ(sun->latitude_deg, 39.742476);
  EXPECT_EQ(sun->longitude_deg, -105.1786);
  EXPECT_EQ(sun->altitude_m, 1830.14);
  EXPECT_EQ(sun->azimuth_deg, 270.0);
  EXPECT_EQ(sun->elevation_deg, -5.5);
}

// Whether the file names the sun's site: if not, a georeferenced terrain's own site replaces the default.
TEST(SettingsTest, TheSunsSiteIsGivenByEitherKey) {
  std::vector<std::string> warnings;
  for (const char* text : {"", "[sun]\nmodel = \"spa\"\naltitude_m = 300\n"}) {
    const Result<Settings> s = parse(text, warnings);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_FALSE(s->sun.site_given) << text;
  }
  for (const char* text : {"[sun]\nlatitude_deg = 49.2\n", "[sun]\nlongitude_deg = 16.6\n"}) {
    const Result<Settings> s = parse(text, warnings);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_TRUE(s->sun.site_given) << text;  // even at the default's own value
  }
}

TEST(SettingsTest, DefaultSunIsTheDefaultSunSource) {
  // The two defaults are written twice (the settings keep the date as text); they must not drift apart.
  const Result<SunSource> sun = sunSource(Settings{}.sun);
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  EXPECT_EQ(*sun, SunSource{});
  Settings::Sun bad;
  bad.date = "midsummer";
  ASSERT_FALSE(sunSource(bad).ok());
  EXPECT_EQ(sunSource(bad).error().message.rfind("sun.date: ", 0), 0u) << sunSource(bad).error().message;
  bad = {};
  bad.model = "moon";
  ASSERT_FALSE(sunSource(bad).ok());
  EXPECT_EQ(sunSource(bad).error().message, "sun.model: unknown model 'moon'");
}

TEST(SettingsTest, InlineAndDottedTablesAreAccepted) {
  std::vector<std::string> warnings;
  Result<Settings> s = parse("window = { width = 800 }\nsky.detail = 12\n", warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->window.width, 800);
  EXPECT_EQ(s->window.height, 720);
  EXPECT_EQ(s->sky.detail, 12);
}

TEST(SettingsTest, WrongTypeNamesLineColumnAndKey) {
  EXPECT_EQ(parseError("[window]\nheight = 720\nwidth = \"wide\"\n"),
            "test.toml:3:9: window.width: expected an integer, got a string");
  EXPECT_EQ(parseError("[window]\nwidth = 12.5\n"),
            "test.toml:2:9: window.width: expected an integer, got a float");
  EXPECT_EQ(parseError("[window]\n  vsync = 1\n"),
            "test.toml:2:11: window.vsync: expected a boolean, got an integer");
  EXPECT_EQ(parseError("[camera]\nfov_deg = \"wide\"\n"),
            "test.toml:2:11: camera.fov_deg: expected a number, got a string");
  EXPECT_EQ(parseError("[terrain]\nmethod = 3\n"),
            "test.toml:2:10: terrain.method: expected a string, got an integer");
  EXPECT_EQ(parseError("sky = 3\n"), "test.toml:1:7: sky: expected a table, got an integer");
  EXPECT_EQ(parseError("[camera]\nposition = [1, \"two\", 3]\n"),
            "test.toml:2:16: camera.position[1]: expected a number, got a string");
  EXPECT_EQ(parseError("[camera]\nposition = [1, 2]\n"),
            "test.toml:2:12: camera.position: expected an array of 3 numbers, got 2 elements");
  EXPECT_EQ(parseError("[camera]\nposition = 5\n"),
            "test.toml:2:12: camera.position: expected an array of 3 numbers, got an integer");
}

TEST(SettingsTest, SyntaxErrorHasLineAndColumn) {
  const std::string message = parseError("[window]\nwidth = 1280\nheight = = 3\n");
  EXPECT_EQ(message.rfind("test.toml:3:", 0), 0u) << message;
  const std::string unclosed = parseError("[window\nwidth = 1\n");
  EXPECT_EQ(unclosed.rfind("test.toml:1:", 0), 0u) << unclosed;
}

TEST(SettingsTest, OutOfRangeIsAnErrorWithPosition) {
  EXPECT_EQ(parseError("[window]\nwidth = 0\n"),
            "test.toml:2:9: window.width: expected an integer in [1, 16384], got 0");
  EXPECT_EQ(parseError("[window]\nheight = 16385\n"),
            "test.toml:2:10: window.height: expected an integer in [1, 16384], got 16385");
  EXPECT_EQ(parseError("[camera]\nfov_deg = 179\n"),
            "test.toml:2:11: camera.fov_deg: expected a value in (1, 179), got 179");
  EXPECT_EQ(parseError("[camera]\nfov_deg = 1\n"),
            "test.toml:2:11: camera.fov_deg: expected a value in (1, 179), got 1");
  EXPECT_EQ(parseError("[sky]\ndetail = 2\n"),
            "test.toml:2:10: sky.detail: expected an integer in [3, 4096], got 2");
  EXPECT_EQ(parseError("[sky]\nmodel = \"bruneton\"\n"),
            "test.toml:2:9: sky.model: expected one of gradient, thesis1, thesis2, thesis3, physical, got "
            "'bruneton'");
  EXPECT_EQ(parseError("[sky]\ntier = 3\n"), "test.toml:2:8: sky.tier: expected a string, got an integer");
  EXPECT_EQ(parseError("[sky]\nsun_size_deg = 0\n"),
            "test.toml:2:16: sky.sun_size_deg: expected a value in [0.001, 30], got 0");
  EXPECT_EQ(parseError("[sky]\nexposure = 0\n"),
            "test.toml:2:12: sky.exposure: expected a value in [1e-06, 1000000], got 0");
  EXPECT_EQ(parseError("[sky]\nexposure = 1e38\n"),
            "test.toml:2:12: sky.exposure: expected a value in [1e-06, 1000000], got 1e+38");
  EXPECT_EQ(parseError("[fog]\ndensity = -0.1\n"),
            "test.toml:2:11: fog.density: expected a value >= 0, got -0.1");
  EXPECT_EQ(parseError("[camera]\nyaw_deg = nan\n"),
            "test.toml:2:11: camera.yaw_deg: expected a finite number, got nan");
  EXPECT_EQ(parseError("[camera]\npitch_deg = inf\n"),
            "test.toml:2:13: camera.pitch_deg: expected a value in [-90, 90], got inf");
  EXPECT_EQ(parseError("[time]\nstart_hour = 24\n"),
            "test.toml:2:14: time.start_hour: expected a value in [0, 24), got 24");
  EXPECT_EQ(parseError("[terrain]\nspacing_m = 0\n"),
            "test.toml:2:13: terrain.spacing_m: expected a value > 0, got 0");
  EXPECT_EQ(parseError("[terrain]\nseed = -1\n"),
            "test.toml:2:8: terrain.seed: expected an integer in [0, 9223372036854775807], got -1");
  EXPECT_EQ(parseError("[terrain]\nmethod = \"\"\n"),
            "test.toml:2:10: terrain.method: expected a non-empty string");
  EXPECT_EQ(parseError("[terrain]\nheight_scale = 1e300\n"),
            "test.toml:2:16: terrain.height_scale: 1e+300 does not fit a 32-bit float");
  EXPECT_EQ(parseError("[camera]\nposition = [0, inf, 0]\n"),
            "test.toml:2:16: camera.position[1]: expected a finite number, got inf");
}

TEST(SettingsTest, BadSunAndLightingAreErrorsWithPosition) {
  EXPECT_EQ(parseError("[sun]\nmodel = \"moon\"\n"),
            "test.toml:2:9: sun.model: expected one of manual, thesis, spa, got 'moon'");
  EXPECT_EQ(parseError("[sun]\nlatitude_deg = 100\n"),
            "test.toml:2:16: sun.latitude_deg: expected a value in [-90, 90], got 100");
  EXPECT_EQ(parseError("[sun]\nlongitude_deg = -180.5\n"),
            "test.toml:2:17: sun.longitude_deg: expected a value in [-180, 180], got -180.5");
  EXPECT_EQ(parseError("[sun]\naltitude_m = 9500\n"),
            "test.toml:2:14: sun.altitude_m: expected a value in [-1000, 9000], got 9500");
  EXPECT_EQ(parseError("[sun]\ndate = 2026-06-21T10:00:00+02:00\n"),
            "test.toml:2:8: sun.date: expected a string, got a date-time");
  const std::string garbage = parseError("[sun]\ndate = \"2026-13-01T10:00:00Z\"\n");
  EXPECT_EQ(garbage,
            "test.toml:2:8: sun.date: date-time \"2026-13-01T10:00:00Z\": column 6: month 13 outside 1..12");
  const std::string no_offset = parseError("[sun]\ndate = \"2026-06-21T10:00:00\"\n");
  EXPECT_EQ(no_offset.rfind("test.toml:2:8: sun.date: ", 0), 0u) << no_offset;
  // Each key's range allows it, SPA's years do not (under any model: the viewer may switch to SPA).
  EXPECT_EQ(parseError("[sun]\nmodel = \"manual\"\ndate = \"7000-01-01T00:00:00Z\"\n"),
            "test.toml:3:8: sun.date: time.year 7000 outside -2000..6000");
  EXPECT_EQ(parseError("[lighting]\nshadows = \"soft\"\n"),
            "test.toml:2:11: lighting.shadows: expected one of exact, map, off, got 'soft'");
  EXPECT_EQ(parseError("[lighting]\nambient_occlusion = \"yes\"\n"),
            "test.toml:2:21: lighting.ambient_occlusion: expected a boolean, got a string");
}

TEST(SettingsTest, UnknownKeysWarnWithPositionAndSuggestion) {
  std::vector<std::string> warnings;
  Result<Settings> s =
      parse("[window]\nwidht = 100\nheight = 600\n\n[skyy]\ndetail = 5\n[fog]\ncolour = 1\n", warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->window.width, 1280);  // the misspelt key is ignored
  EXPECT_EQ(s->window.height, 600);
  EXPECT_EQ(s->sky.detail, 32);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], "test.toml:2:1: unknown key 'window.widht' (did you mean 'window.width'?)");
  EXPECT_EQ(warnings[1], "test.toml:5:2: unknown key 'skyy' (did you mean 'sky'?)");
  EXPECT_EQ(warnings[2], "test.toml:8:1: unknown key 'fog.colour'");  // too far from 'density'
}

TEST(SettingsTest, WarningsAreAppendedNotReplaced) {
  std::vector<std::string> warnings = {"earlier"};
  Result<Settings> s = parse("nonsense = 1\n", warnings);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "earlier");
  EXPECT_EQ(warnings[1], "test.toml:1:1: unknown key 'nonsense'");
}

// A file of the repository's examples/ (core/tests/data may not exist, so the ".." is resolved lexically
// rather than through the file system).
std::string examplePath(const char* name) {
  return (std::filesystem::path(KRAJINA_TEST_DATA_DIR) / ".." / ".." / ".." / "examples" / name)
      .lexically_normal()
      .string();
}

TEST(SettingsTest, ExampleFileEqualsDefaults) {
  std::vector<std::string> warnings;
  Result<Settings> s = loadSettings(examplePath("krajina.toml"), warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(*s, Settings{});
}

// The example for Debian's Extreme Tux Racer textures parses cleanly and names a file for every layer (the
// files themselves are not needed here: reading them is the apps' and LayerFilesTest's).
TEST(SettingsTest, TheDebianTexturesExampleNamesEveryLayer) {
  std::vector<std::string> warnings;
  Result<Settings> s = loadSettings(examplePath("etr-textures.toml"), warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(s->materials.layer_size, 256);
  for (const std::string& layer : s->materials.layers) {
    EXPECT_TRUE(layer.starts_with("/usr/share/games/etr/terrains/")) << layer;
    EXPECT_TRUE(layer.ends_with(".png")) << layer;
  }
}

TEST(SettingsTest, LoadFromFileAndMissingFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "krajina_SettingsTest_Load";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "k.toml").string();
  {
    std::ofstream out(path);
    out << "[sky]\nrings = 4\nring = 5\n";
  }
  std::vector<std::string> warnings;
  Result<Settings> s = loadSettings(path, warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->sky.rings, 4);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path + ":3:1: unknown key 'sky.ring' (did you mean 'sky.rings'?)");

  Result<Settings> missing = loadSettings((dir / "absent.toml").string(), warnings);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("absent.toml"), std::string::npos) << missing.error().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace krajina

namespace krajina {
namespace {

TEST(SettingsMaterialsTest, TheTableAndItsLayersAreRead) {
  std::vector<std::string> warnings;
  auto s = parse(R"([lighting]
model = "lightmap"
[materials]
mode = "detail"
snow_line_m = 2600
tree_line_m = 1700.5
seed = 9
layer_size = 256
splat_near_m = 100
splat_far_m = 900
splat_cache = "off"
splat_map = "paint/w0123.png"
splat_map_2 = "paint/w4567.png"
[materials.layers]
rock = "textures/Rock023"
dry_grass = "g/Grass_Color.png"
)",
                 warnings);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(s->lighting.model, "lightmap");
  EXPECT_EQ(s->materials.mode, "detail");
  EXPECT_EQ(s->materials.snow_line_m, 2600.0f);
  EXPECT_EQ(s->materials.tree_line_m, 1700.5f);
  EXPECT_EQ(s->materials.seed, 9u);
  EXPECT_EQ(s->materials.layer_size, 256);
  EXPECT_EQ(s->materials.splat_near_m, 100.0f);
  EXPECT_EQ(s->materials.splat_far_m, 900.0f);
  EXPECT_EQ(s->materials.splat_cache, "off");
  EXPECT_EQ(s->materials.layers[int(MaterialLayer::Rock)], "textures/Rock023");
  EXPECT_EQ(s->materials.layers[int(MaterialLayer::DryGrass)], "g/Grass_Color.png");
  EXPECT_EQ(s->materials.layers[int(MaterialLayer::Snow)], "");
  EXPECT_EQ(s->materials.splat_map, "paint/w0123.png");
  EXPECT_EQ(s->materials.splat_map_2, "paint/w4567.png");
  EXPECT_EQ(s->materials.control_map, "");
  // Defaults: splat, per-pixel, lines unset.
  auto d = parse("", warnings);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->materials.mode, "splat");
  EXPECT_EQ(d->materials.splat_cache, "auto");
  EXPECT_EQ(d->lighting.model, "per-pixel");
  EXPECT_FALSE(d->materials.snow_line_m);
}

TEST(SettingsMaterialsTest, BadValuesNameTheKey) {
  EXPECT_NE(
      parseError("[materials]\nmode = \"plastic\"\n").find("test.toml:2:8: materials.mode: expected one of"),
      std::string::npos);
  EXPECT_NE(
      parseError("[materials]\nlayer_size = 100\n").find("materials.layer_size: expected a power of two"),
      std::string::npos);
  EXPECT_NE(parseError("[materials]\nlayer_size = 8192\n").find("materials.layer_size"), std::string::npos);
  EXPECT_NE(parseError("[materials]\nsplat_cache = \"yes\"\n").find("materials.splat_cache: expected one of"),
            std::string::npos);
  EXPECT_NE(parseError("[materials]\nsplat_near_m = 500\nsplat_far_m = 400\n")
                .find("materials.splat_far_m: expected more than splat_near_m"),
            std::string::npos);
  const std::string moss = parseError("[materials.layers]\nmoss = \"x\"\n");
  EXPECT_NE(moss.find("test.toml:2:1: materials.layers.moss: unknown layer; the layers are rock, scree"),
            std::string::npos)
      << moss;
  EXPECT_NE(parseError("[materials.layers]\nrock = 3\n").find("materials.layers.rock: expected a string"),
            std::string::npos);
  EXPECT_NE(parseError("[materials.layers]\nrock = \"\"\n")
                .find("materials.layers.rock: expected a non-empty path"),
            std::string::npos);
  EXPECT_NE(parseError("[materials]\nlayers = 1\n").find("materials.layers: expected a table"),
            std::string::npos);
  EXPECT_NE(parseError("[materials]\nsplat_map_2 = \"b.png\"\n")
                .find("materials.splat_map_2: needs splat_map (layers 0-3) beside it"),
            std::string::npos);
  EXPECT_NE(parseError("[materials]\nsplat_map = \"a.png\"\ncontrol_map = \"c.png\"\n")
                .find("test.toml:3:15: materials.control_map: expected either control_map or splat_map"),
            std::string::npos);
  EXPECT_NE(
      parseError("[materials]\ncontrol_map = \"\"\n").find("materials.control_map: expected a non-empty"),
      std::string::npos);
  EXPECT_NE(parseError("[lighting]\nmodel = \"flat\"\n")
                .find("lighting.model: expected one of per-pixel, lightmap"),
            std::string::npos);
}

}  // namespace
}  // namespace krajina
