// The settings file (SPEC §4): one TOML file, read once at start-up into plain structs that the apps and the
// library read. Every key, its default and unit is documented in docs/settings.md; examples/krajina.toml
// lists them all with their defaults.
//
// Errors (Error, the file is not used): a TOML syntax error, a value of the wrong type, a value out of range
// — each message is "<file>:<line>:<column>: <key>: <what was wrong>". Warnings (the key is ignored): an
// unknown table or key, "<file>:<line>:<column>: unknown key 'window.widht' (did you mean 'window.width'?)".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/result.h"
#include "krajina/core/sun_source.h"

namespace krajina {

struct Settings {
  struct Window {
    int width = 1280;  // pixels, 1..16384
    int height = 720;  // pixels, 1..16384
    bool vsync = true;
    int fps_limit = 0;  // frames per second, 0 = no limit
    bool fullscreen = false;
    bool operator==(const Window&) const = default;
  } window;

  struct Sky {
    int detail = 32;                 // dome segments around the horizon (360°), >= 3
    int rings = 16;                  // rings of vertices from 0° to 90° elevation, >= 1
    std::string model = "physical";  // sky.h: gradient, thesis1, thesis2, thesis3, physical
    std::string tier = "auto";       // sky.h: auto, vertex, pixel
    std::string sun_shape = "quad";  // sky.h: quad, disc, none
    double sun_size_deg = 0.533;     // the drawn sun's angular diameter, (0, 30]
    bool aerial_perspective = true;  // the physical sky's haze over distant terrain
    double exposure = 1.0;           // multiplies the linear image before the tone curve, > 0
    bool auto_exposure = true;       // physical sky: exposure follows the sun (sky.h autoExposure)
    bool operator==(const Sky&) const = default;
  } sky;

  struct Terrain {
    std::string source;                // heightmap path; empty = the built-in procedural generator
    int generator_size = 1025;         // generator samples per side, 17..16385
    std::uint64_t seed = 1;            // generator seed, 0..2^63-1 (TOML integers are signed 64-bit)
    std::optional<float> spacing_m;    // metres per sample; unset = the source's own (or the generator's)
    float height_scale = 1.0f;         // multiplies every height, > 0
    float height_range_m = 1000.0f;    // generator: lowest valley to highest peak, > 0
    std::string method = "reference";  // LOD method name; the LOD module checks that it exists
    float error_px = 2.0f;             // allowed screen-space error τ in pixels, > 0
    bool operator==(const Terrain&) const = default;
  } terrain;

  struct Camera {
    std::optional<glm::dvec3> position;  // metres, world; unset = the default view (views.h)
    double yaw_deg = 0.0;                // degrees, any finite value
    double pitch_deg = 0.0;              // degrees, -90..90
    double fov_deg = 60.0;               // vertical field of view in degrees, (1, 179)
    double eye_height_m = 1.8;           // walking eye height above the ground, >= 0
    double speed_mps = 50.0;             // flying speed in metres per second, > 0
    bool operator==(const Camera&) const = default;
  } camera;

  struct Time {
    double start_hour = 10.0;  // scene time of day at start, hours, [0, 24)
    double speed = 1.0;        // scene seconds per real second; 0 stops, negative runs backwards
    bool operator==(const Time&) const = default;
  } time;

  // The sun's description (sun_source.h; sunSource() below turns it into a SunSource).
  struct Sun {
    std::string model = "manual";                    // sun_source.h: manual, thesis, spa
    double azimuth_deg = 135.0;                      // manual: degrees clockwise from north, any finite value
    double elevation_deg = 35.0;                     // manual: degrees above the horizon, -90..90
    std::string date = "2026-06-21T10:00:00+02:00";  // thesis (its time of day) and spa: ISO 8601 with offset
    double latitude_deg = 49.2;                      // spa: north positive, -90..90
    double longitude_deg = 16.6;                     // spa: east positive, -180..180
    double altitude_m = 0.0;                         // spa: the observer above sea level, -1000..9000
    // Whether the file named latitude_deg or longitude_deg: if not, a georeferenced terrain's own site
    // replaces the defaults above (apps: sunAtTerrainSite).
    bool site_given = false;
    bool operator==(const Sun&) const = default;
  } sun;

  // The terrain's lighting.
  struct Lighting {
    // The shadows the terrain casts on itself, in gl::TerrainShadows's order: the CPU's exact sweep, the
    // GPU's shadow map, none.
    static constexpr std::array<std::string_view, 3> kShadowsNames{"exact", "map", "off"};
    std::string shadows = "exact";
    bool ambient_occlusion = true;  // the sky light reaches valleys less (the sky-visibility bake)
    // per-pixel (the default) or lightmap: the baked Phong light map as a texture (the thesis's method).
    static constexpr std::array<std::string_view, 2> kModelNames{"per-pixel", "lightmap"};
    std::string model = "per-pixel";
    bool operator==(const Lighting&) const = default;
  } lighting;

  // The terrain's colouring (materials.h, material_layers.h).
  struct Materials {
    std::string mode = "splat";  // materials.h kMaterialModeNames: vertex, texture, detail, splat
    // metres; unset: from the terrain's latitude when it is georeferenced, else from [sun] latitude_deg
    std::optional<float> snow_line_m, tree_line_m;
    std::uint64_t seed = 1;       // the procedural layers and the rules' noise
    int layer_size = 512;         // texels per side of each procedural layer: a power of two, 16..4096
    float splat_near_m = 250.0f;  // splat: the layers alone up to here (metres from the camera) ...
    float splat_far_m = 1000.0f;  // ... blended into the colour map, which alone remains from here
    // splat: read from the splat cache (gl/splat_cache.h): on, off, or auto (the command's default: on for
    // view and bench flight, off for render).
    std::string splat_cache = "auto";
    static constexpr std::array<std::string_view, 3> kSplatCacheNames{"auto", "on", "off"};
    // [materials.layers]: a user's texture per layer name (rock, scree, grass, dry_grass, soil, sand, snow,
    // ice): a directory found by PBR naming or the albedo file; unnamed layers stay procedural.
    std::array<std::string, 8> layers;
    // A user's splat map over the rules (splat_files.h): weights of layers 0–3 (and 4–7), or a control
    // map of ids + blend; not both. Relative paths, like the layers', from the settings file's directory.
    std::string splat_map, splat_map_2, control_map;
    bool operator==(const Materials&) const = default;
  } materials;

  struct Fog {
    // Exponential fog coefficient per metre, >= 0; unset: by the map's extent (first_view.h: 0.8 / extent).
    std::optional<double> density;
    bool operator==(const Fog&) const = default;
  } fog;

  bool operator==(const Settings&) const = default;
};

// Parses TOML text. source_name names the text in messages (usually its path). Unknown keys and tables are
// appended to warnings and otherwise ignored; keys not given keep their defaults.
Result<Settings> parseSettings(std::string_view toml_text, std::string_view source_name,
                               std::vector<std::string>& warnings);

// Reads and parses a file; a missing or unreadable file is an Error.
Result<Settings> loadSettings(const std::string& path, std::vector<std::string>& warnings);

// The [sun] table as a SunSource (the fields it has no key for keep SunSource's defaults). parseSettings has
// checked what it read, so an Error here means a Settings built by hand: "sun.date: ..." or "sun.model: ...".
Result<SunSource> sunSource(const Settings::Sun& sun);

}  // namespace krajina
