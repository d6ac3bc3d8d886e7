// The frame's structure (issue 11): typed uniform blocks that match their C++ structs, the frame as a list of
// passes that leave nothing bound, one linear HDR frame resolved once (the sun added in radiance), LOD method
// switching that keeps the lighting and the sky, and a height fog continuous across the camera's altitude.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/display_transform.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/shaders.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

struct Member {
  const char* name;
  std::size_t offset;
};

// Checks a block of `program` against its C++ struct: binding, size, member count and each member's offset.
void expectBlock(GLuint program, const char* block, GLuint binding, std::size_t bytes,
                 const std::vector<Member>& members) {
  SCOPED_TRACE(block);
  const GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, block);
  ASSERT_NE(index, GL_INVALID_INDEX) << "the block is not active in the program";
  const GLenum props[] = {GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE, GL_NUM_ACTIVE_VARIABLES};
  GLint values[3] = {};
  glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, index, 3, props, 3, nullptr, values);
  EXPECT_EQ(GLuint(values[0]), binding);
  EXPECT_EQ(std::size_t(values[1]), bytes);
  EXPECT_EQ(std::size_t(values[2]), members.size()) << "a member is missing from the C++ list below";
  for (const Member& m : members) {
    const std::string name = std::string(block) + "." + m.name;
    const GLuint u = glGetProgramResourceIndex(program, GL_UNIFORM, name.c_str());
    ASSERT_NE(u, GL_INVALID_INDEX) << name;
    const GLenum offset_prop = GL_OFFSET;
    GLint offset = -1;
    glGetProgramResourceiv(program, GL_UNIFORM, u, 1, &offset_prop, 1, nullptr, &offset);
    EXPECT_EQ(std::size_t(offset), m.offset) << name;
  }
}

#define KRAJINA_MEMBER(Type, name) \
  Member {                         \
#name, offsetof(Type, name)    \
  }

TEST(UniformBlockGLTest, EveryBlockMatchesItsCppStructByIntrospection) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  // The terrain's program reads every block.
  auto program = buildProgram({"terrain_static.vert", "terrain.frag"});
  ASSERT_TRUE(program.ok()) << program.error().message;
  const GLuint p = program->id();
  expectBlock(p, "FrameBlock", KRAJINA_UBO_FRAME, sizeof(FrameBlock),
              {KRAJINA_MEMBER(FrameBlock, viewProjRel), KRAJINA_MEMBER(FrameBlock, invViewProjRel),
               KRAJINA_MEMBER(FrameBlock, cameraPos), KRAJINA_MEMBER(FrameBlock, viewport),
               KRAJINA_MEMBER(FrameBlock, exposure), KRAJINA_MEMBER(FrameBlock, fogDensity),
               KRAJINA_MEMBER(FrameBlock, fogFalloff), KRAJINA_MEMBER(FrameBlock, fogHeight_m),
               KRAJINA_MEMBER(FrameBlock, aerialPerspective), KRAJINA_MEMBER(FrameBlock, aerialDepth_km),
               KRAJINA_MEMBER(FrameBlock, pad0), KRAJINA_MEMBER(FrameBlock, pad1)});
  expectBlock(p, "TerrainBlock", KRAJINA_UBO_TERRAIN, sizeof(TerrainBlock),
              {KRAJINA_MEMBER(TerrainBlock, spacing_m), KRAJINA_MEMBER(TerrainBlock, widthSamples),
               KRAJINA_MEMBER(TerrainBlock, heightSamples), KRAJINA_MEMBER(TerrainBlock, minHeight_m),
               KRAJINA_MEMBER(TerrainBlock, maxHeight_m), KRAJINA_MEMBER(TerrainBlock, pad0),
               KRAJINA_MEMBER(TerrainBlock, pad1), KRAJINA_MEMBER(TerrainBlock, pad2)});
  expectBlock(
      p, "LightingBlock", KRAJINA_UBO_LIGHTING, sizeof(LightingBlock),
      {KRAJINA_MEMBER(LightingBlock, lightViewProj), KRAJINA_MEMBER(LightingBlock, shadowMode),
       KRAJINA_MEMBER(LightingBlock, sunVisibilityTransposed),
       KRAJINA_MEMBER(LightingBlock, ambientOcclusion), KRAJINA_MEMBER(LightingBlock, sunInSurface),
       KRAJINA_MEMBER(LightingBlock, shadowDepthBias), KRAJINA_MEMBER(LightingBlock, shadowNormalOffset_m),
       KRAJINA_MEMBER(LightingBlock, shadowTexel), KRAJINA_MEMBER(LightingBlock, pad1),
       KRAJINA_MEMBER(LightingBlock, casterStepX_m), KRAJINA_MEMBER(LightingBlock, casterStepZ_m),
       KRAJINA_MEMBER(LightingBlock, pad2), KRAJINA_MEMBER(LightingBlock, pad3)});
  expectBlock(
      p, "MaterialBlock", KRAJINA_UBO_MATERIAL, sizeof(MaterialBlock),
      {KRAJINA_MEMBER(MaterialBlock, layerTileInv), KRAJINA_MEMBER(MaterialBlock, layerUvOrigin),
       KRAJINA_MEMBER(MaterialBlock, detailUvOrigin), KRAJINA_MEMBER(MaterialBlock, switchOrigin),
       KRAJINA_MEMBER(MaterialBlock, mode), KRAJINA_MEMBER(MaterialBlock, lighting),
       KRAJINA_MEMBER(MaterialBlock, splatNear_m), KRAJINA_MEMBER(MaterialBlock, splatFar_m),
       KRAJINA_MEMBER(MaterialBlock, detailTileInv), KRAJINA_MEMBER(MaterialBlock, macroTileInv),
       KRAJINA_MEMBER(MaterialBlock, heightBlendDepth), KRAJINA_MEMBER(MaterialBlock, biplanarBelow)});
  expectBlock(p, "SkyBlock", KRAJINA_UBO_SKY, sizeof(SkyBlock),
              {KRAJINA_MEMBER(SkyBlock, sunDirection), KRAJINA_MEMBER(SkyBlock, sunColor),
               KRAJINA_MEMBER(SkyBlock, zenith), KRAJINA_MEMBER(SkyBlock, horizon),
               KRAJINA_MEMBER(SkyBlock, ambient), KRAJINA_MEMBER(SkyBlock, thesisLight),
               KRAJINA_MEMBER(SkyBlock, thesisFar), KRAJINA_MEMBER(SkyBlock, thesisZenith),
               KRAJINA_MEMBER(SkyBlock, model), KRAJINA_MEMBER(SkyBlock, thesisSunAdded),
               KRAJINA_MEMBER(SkyBlock, thesisSunFloor), KRAJINA_MEMBER(SkyBlock, sunShape),
               KRAJINA_MEMBER(SkyBlock, sunQuadHalfTan), KRAJINA_MEMBER(SkyBlock, horizonZenithAngle),
               KRAJINA_MEMBER(SkyBlock, horizonBeta), KRAJINA_MEMBER(SkyBlock, pad0)});
  expectBlock(p, "AtmosphereBlock", KRAJINA_UBO_ATMOSPHERE, sizeof(AtmosphereBlock),
              {KRAJINA_MEMBER(AtmosphereBlock, radii), KRAJINA_MEMBER(AtmosphereBlock, rayleigh),
               KRAJINA_MEMBER(AtmosphereBlock, mie), KRAJINA_MEMBER(AtmosphereBlock, ozone),
               KRAJINA_MEMBER(AtmosphereBlock, ozoneLayer), KRAJINA_MEMBER(AtmosphereBlock, groundAlbedo)});
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

FrameSettings defaultFrame(const Heightfield& field) {
  FrameSettings fs;
  fs.camera = defaultCamera(field);
  fs.width_px = 320;
  fs.height_px = 180;
  fs.sunDirection = directionFromAngles(135, 35);
  return fs;
}

// Every texture unit and uniform/storage binding the passes use is empty after the frame.
void expectNothingBound() {
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (GLuint unit = 0; unit <= KRAJINA_TEX_LIGHT_MAP; ++unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    for (GLenum target : {GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_2D_ARRAY, GL_TEXTURE_BINDING_3D,
                          GL_TEXTURE_BINDING_CUBE_MAP}) {
      GLint bound = -1;
      glGetIntegerv(target, &bound);
      EXPECT_EQ(bound, 0) << "texture unit " << unit;
    }
  }
  glActiveTexture(GLenum(active));
  for (GLuint index = 0; index <= KRAJINA_UBO_MATERIAL; ++index) {
    GLint bound = -1;
    glGetIntegeri_v(GL_UNIFORM_BUFFER_BINDING, index, &bound);
    EXPECT_EQ(bound, 0) << "uniform block " << index;
  }
  GLint ssbo = -1;
  glGetIntegeri_v(GL_SHADER_STORAGE_BUFFER_BINDING, KRAJINA_SSBO_RING_LEVELS, &ssbo);
  EXPECT_EQ(ssbo, 0);
  GLint program = -1;
  glGetIntegerv(GL_CURRENT_PROGRAM, &program);
  EXPECT_EQ(program, 0);
}

TEST(RendererGLTest, TheFrameIsAListOfPassesThatLeaveNothingBound) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = defaultFrame(scene.field);
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->lastPasses(),
            (std::vector<std::string_view>{"terrain top plane", "terrain", "terrain far field", "sky", "sun",
                                           "resolve"}));
  expectNothingBound();
  // The top plane and the far field are splat's (the default; the hills are nowhere steeper than the
  // biplanar threshold): the other modes draw the terrain in one pass.
  fs.materials = MaterialMode::Texture;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->lastPasses(),
            (std::vector<std::string_view>{"terrain", "sky", "sun", "resolve"}));
  fs.materials = MaterialMode::Splat;
  // The GPU shadow map's depth pass runs first when the sun moved, and only then.
  fs.terrainShadows = TerrainShadows::Map;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->lastPasses(),
            (std::vector<std::string_view>{"sun shadow map", "terrain top plane", "terrain",
                                           "terrain far field", "sky", "sun", "resolve"}));
  expectNothingBound();
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->lastPasses().front(), "terrain top plane");
  // The debug overlay (F3) before the resolve: the reference draws level 0 only, red, at half opacity over
  // the lit terrain, so the bottom of the frame turns red without losing its shading.
  fs.terrainShadows = TerrainShadows::Exact;
  const auto plain = testing::renderRgb(*scene.renderer, target, fs, list);
  fs.colorByLevel = true;
  const auto tinted = testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->lastPasses(),
            (std::vector<std::string_view>{"terrain top plane", "terrain", "terrain far field", "sky", "sun",
                                           "debug overlay", "resolve"}));
  expectNothingBound();
  long redder = 0, n = 0;
  int plain_lo = 255, plain_hi = 0, tinted_lo = 255, tinted_hi = 0;
  for (int y = fs.height_px * 3 / 4; y < fs.height_px; ++y)
    for (int x = 0; x < fs.width_px; ++x, ++n) {
      const std::size_t k = (std::size_t(y) * std::size_t(fs.width_px) + std::size_t(x)) * 3;
      redder += (int(tinted[k]) - int(tinted[k + 1])) > (int(plain[k]) - int(plain[k + 1])) + 20;
      const int p = plain[k] + plain[k + 1] + plain[k + 2], t = tinted[k] + tinted[k + 1] + tinted[k + 2];
      plain_lo = std::min(plain_lo, p), plain_hi = std::max(plain_hi, p);
      tinted_lo = std::min(tinted_lo, t), tinted_hi = std::max(tinted_hi, t);
    }
  testing::saveForInspection("overlay_levels", tinted, fs.width_px, fs.height_px);
  EXPECT_GT(redder, n * 9 / 10);
  ASSERT_GT(plain_hi - plain_lo, 20);
  EXPECT_GT(tinted_hi - tinted_lo, (plain_hi - plain_lo) / 3) << "the overlay hid the shading";
  fs.colorByLevel = false;
  // No sun drawn: no sun pass.
  fs.sky.sunShape = SunShape::None;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(
      scene.renderer->lastPasses(),
      (std::vector<std::string_view>{"terrain top plane", "terrain", "terrain far field", "sky", "resolve"}));
  // Timed passes (FrameSettings::timePasses, `bench flight --pass-times`): one step per pass, in the frame's
  // order, after the preparation and the terrain drawer's packing; each one's times non-negative, the same
  // picture as without, and nothing recorded when it is off.
  const auto untimed = testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_TRUE(scene.renderer->lastPassTimes().empty());
  fs.timePasses = true;
  EXPECT_EQ(testing::renderRgb(*scene.renderer, target, fs, list), untimed);
  const auto& steps = scene.renderer->lastPassTimes();
  ASSERT_EQ(steps.size(), scene.renderer->lastPasses().size() + 2);
  EXPECT_EQ(steps[0].name, "prepare");
  EXPECT_EQ(steps[1].name, "terrain drawer");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (k > 1) {
      EXPECT_EQ(steps[k].name, scene.renderer->lastPasses()[k - 2]);
    }
    EXPECT_GE(steps[k].wall_ms, 0.0) << steps[k].name;
    EXPECT_GE(steps[k].cpu_ms, 0.0) << steps[k].name;
  }
  fs.timePasses = false;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_TRUE(scene.renderer->lastPassTimes().empty());
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The displayed image is the CPU display transform (core/display_transform.h) of the linear frame, within the
// dither's ±1 LSB and 16-bit float rounding: one resolve, one tone curve. Where the sun is drawn, its
// radiance adds to the sky's in the linear frame, so the sun's centre shows the tone curve of the sum — not
// the sum of two tone-mapped values, which saturates a dim dusk sun to white.
TEST(RendererGLTest, OneResolveToneMapsTheLinearFrameWithTheSunAddedInRadiance) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = defaultFrame(scene.field);
  // Look at a low sun in the west, just above the terrain.
  fs.sunDirection = directionFromAngles(250, 6);
  fs.camera.yaw_deg = 250;
  fs.camera.pitch_deg = 6;
  fs.sky.sunShape = SunShape::Disc;
  fs.sky.sunSize_deg = 4.0;  // a disc of many pixels
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  const auto with_sun = testing::renderRgb(*scene.renderer, target, fs, list);
  const std::vector<float> linear_sun = scene.renderer->readLinearRgb();
  const float exposure = float(scene.renderer->sky().exposure());
  fs.sky.sunShape = SunShape::None;
  const auto without = testing::renderRgb(*scene.renderer, target, fs, list);
  const std::vector<float> linear_sky = scene.renderer->readLinearRgb();
  ASSERT_EQ(linear_sun.size(), with_sun.size());

  int worst = 0;
  for (std::size_t k = 0; k < with_sun.size(); ++k) {
    const int c = int(k % 3);
    const glm::vec3 l(linear_sun[k - std::size_t(c)], linear_sun[k - std::size_t(c) + 1],
                      linear_sun[k - std::size_t(c) + 2]);
    const float want = displayFromLinear(l, exposure)[c] * 255.0f;
    worst = std::max(worst, int(std::lround(std::abs(want - float(with_sun[k])))));
  }
  EXPECT_LE(worst, 2) << "the displayed frame is not the display transform of the linear frame";

  // The sun's centre: the linear difference is the sun's radiance, and the displayed value is the transform
  // of sky + sun, darker than the sum of the two transformed values whenever that sum is below white.
  const glm::vec2 centre = glm::vec2(fs.width_px, fs.height_px) * 0.5f;  // the camera looks at the sun
  const std::size_t k = (std::size_t(centre.y) * std::size_t(fs.width_px) + std::size_t(centre.x)) * 3;
  const glm::vec3 sky(linear_sky[k], linear_sky[k + 1], linear_sky[k + 2]);
  const glm::vec3 sum(linear_sun[k], linear_sun[k + 1], linear_sun[k + 2]);
  const glm::vec3 sun = sum - sky;
  EXPECT_GT(sun.x, 0.05f) << "no sun at the frame's centre";
  const glm::vec3 added_display = displayFromLinear(sky, exposure) + displayFromLinear(sun, exposure);
  const glm::vec3 shown = displayFromLinear(sum, exposure);
  EXPECT_LT(shown.x, added_display.x - 0.02f);
  EXPECT_NEAR(float(with_sun[k]) / 255.0f, shown.x, 2.0f / 255.0f);
  EXPECT_NEAR(float(without[k]) / 255.0f, displayFromLinear(sky, exposure).x, 2.0f / 255.0f);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(RendererGLTest, SwitchingTheLodMethodKeepsTheLightingAndTheSky) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = defaultFrame(scene.field);
  RenderTarget target(fs.width_px, fs.height_px);
  const auto reference = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  const Sky* sky = &scene.renderer->sky();
  const TerrainLighting* lighting = &scene.renderer->lighting();
  EXPECT_EQ(lighting->skyVisibilityBakes(), 1);
  for (const std::string& name : lodMethodNames()) {
    SCOPED_TRACE(name);
    auto method = makeLodMethod(name);
    ASSERT_TRUE(method.ok());
    ASSERT_TRUE((*method)->build(scene.field, {}).ok());
    ASSERT_TRUE(scene.renderer->setLodMethod(**method).ok());
    DrawList list;
    (*method)->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
    const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
    EXPECT_EQ(&scene.renderer->sky(), sky);
    EXPECT_EQ(&scene.renderer->lighting(), lighting);
    EXPECT_EQ(lighting->skyVisibilityBakes(), 1) << "switching the method baked the AO again";
    // The same landscape: at most a few per cent of pixels differ by more than a little.
    std::size_t differ = 0;
    for (std::size_t k = 0; k < img.size(); ++k) differ += std::abs(int(img[k]) - int(reference[k])) > 24;
    EXPECT_LT(differ, img.size() / 20);
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// A render scale below 1 renders the HDR frame smaller and the resolve upscales it to the output: the same
// picture, softer (and a quarter of the shading at 0.5).
TEST(RendererGLTest, ARenderScaleRendersSmallerAndTheResolveUpscales) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = defaultFrame(scene.field);
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  const auto full = testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->readLinearRgb().size(), std::size_t(fs.width_px) * std::size_t(fs.height_px) * 3);
  fs.renderScale = 0.5;
  const auto half = testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->readLinearRgb().size(),
            std::size_t(fs.width_px / 2) * std::size_t(fs.height_px / 2) * 3);
  testing::saveForInspection("render_scale_half", half, fs.width_px, fs.height_px);
  ASSERT_EQ(half.size(), full.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < full.size(); ++k) sum += std::abs(int(full[k]) - int(half[k]));
  EXPECT_LT(sum / double(full.size()), 6.0) << "not the same picture";
  EXPECT_GT(sum, 0.0) << "not rendered at another size";
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Through the resource cache, a second renderer of the same terrain reuses the first's sky-visibility bake
// while it lives; another terrain key bakes its own.
TEST(RendererGLTest, TheSkyVisibilityBakeIsTheCachesResourcePerTerrain) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  ResourceCache cache;
  RendererOptions options;
  options.cache = &cache;
  options.terrain = {"hills", "test"};
  auto first = Renderer::create(scene.field, *scene.method, options);
  ASSERT_TRUE(first.ok()) << first.error().message;
  auto second = Renderer::create(scene.field, *scene.method, options);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ((*first)->lighting().skyVisibilityBakes(), 1);
  EXPECT_EQ((*second)->lighting().skyVisibilityBakes(), 0) << "baked again";
  options.terrain.variant = "other";
  auto third = Renderer::create(scene.field, *scene.method, options);
  ASSERT_TRUE(third.ok());
  EXPECT_EQ((*third)->lighting().skyVisibilityBakes(), 1);
  // The same picture either way.
  FrameSettings fs = defaultFrame(scene.field);
  RenderTarget target(fs.width_px, fs.height_px);
  const DrawList list = scene.select(fs);
  EXPECT_EQ(testing::renderRgb(**first, target, fs, list), testing::renderRgb(**second, target, fs, list));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The height fog alone over a field (the physical sky, no aerial perspective, shadows or AO, no sky drawn),
// 320×180 from `camera` looking east at `pitch`: the linear frame with the fog (4·10⁻⁴ per metre) and
// without. Empty frames when the scene cannot be made.
struct FogAlone {
  FrameSettings fs;
  std::vector<float> fogged, clear;
};
FogAlone renderFogAlone(Heightfield field, glm::dvec3 camera, double pitch_deg, glm::vec3 sun,
                        MaterialMode materials = MaterialMode::Splat) {
  FogAlone r;
  testing::ReferenceScene scene(std::move(field));
  EXPECT_TRUE(scene.ok());
  if (!scene.ok()) return r;
  FrameSettings& fs = r.fs;
  fs.width_px = 320;
  fs.height_px = 180;
  fs.camera.position_m = camera;
  fs.camera.yaw_deg = 90.0;
  fs.camera.pitch_deg = pitch_deg;
  fs.sunDirection = sun;
  fs.materials = materials;
  fs.sky.model = SkyModel::Physical;
  fs.sky.aerialPerspective = false;  // the fog alone
  fs.terrainShadows = TerrainShadows::Off;
  fs.ambientOcclusion = false;
  fs.drawSky = false;
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  fs.fogDensity_per_m = 4e-4;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  r.fogged = scene.renderer->readLinearRgb();
  fs.fogDensity_per_m = 0.0;
  (void)testing::renderRgb(*scene.renderer, target, fs, list);
  r.clear = scene.renderer->readLinearRgb();
  fs.fogDensity_per_m = 4e-4;
  return r;
}

// A ramp rising eastwards that passes through the camera's altitude ahead of it: in the fogged-minus-unfogged
// linear image, each column's fog changes smoothly from row to row, with no step at the row where the terrain
// crosses the camera's altitude plane. Fails on the code before issue 11 (a step 10× its neighbours'): the
// fog's colour was the physical sky's towards the point, whose sky view is another quantity below the
// horizon.
TEST(AtmosphereGLTest, HeightFogIsContinuousAcrossTheCameraAltitudePlane) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const int n = 257;
  Heightfield ramp(n, n, 20.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) ramp.at(i, j) = 100.0f + 0.05f * float(i) * 20.0f;
  ramp.updateRange();
  // The ramp is at 200 m at x = 2000, 1500 m ahead; the physical sky's view differs above and below the
  // horizon. The fogged-minus-unfogged image holds the surface's colour (the fog dims it), so the ramp is
  // drawn with the colour map alone: the splat's texture detail (stone edges, its anti-tiling copies' switch)
  // would be row-to-row changes of its own.
  const FogAlone r = renderFogAlone(std::move(ramp), {500.0, 200.0, 2560.0}, -2.0,
                                    directionFromAngles(200, 40), MaterialMode::Texture);
  ASSERT_FALSE(r.fogged.empty());
  const FrameSettings& fs = r.fs;
  const std::vector<float>&fogged = r.fogged, &clear = r.clear;
  testing::saveLinearForInspection("fog_ramp", fogged, fs.width_px, fs.height_px);

  // The green channel's fog difference per row, down the middle columns (the ramp is uniform across them).
  const auto diff = [&](int x, int y) {
    const std::size_t k = (std::size_t(y) * std::size_t(fs.width_px) + std::size_t(x)) * 3 + 1;
    return double(fogged[k]) - double(clear[k]);
  };
  const auto terrain = [&](int x, int y) {
    const std::size_t k = (std::size_t(y) * std::size_t(fs.width_px) + std::size_t(x)) * 3;
    return clear[k] + clear[k + 1] + clear[k + 2] > 0.0f;  // the clear colour is black
  };
  double worst_ratio = 0.0;
  int rows_checked = 0;
  for (int x = 140; x < 180; x += 4) {
    std::vector<double> d;
    for (int y = 0; y < fs.height_px; ++y)
      if (terrain(x, y)) d.push_back(diff(x, y));
    ASSERT_GT(d.size(), 60u) << "the ramp should fill most of the column";
    // Row-to-row changes: a seam is one change far larger than its neighbours'.
    for (std::size_t k = 4; k + 4 < d.size(); ++k) {
      const double here = std::abs(d[k] - d[k - 1]);
      double around = 0.0;
      for (std::size_t m : {k - 3, k - 2, k - 1, k + 1, k + 2, k + 3})
        around = std::max(around, std::abs(d[m] - d[m - 1]));
      worst_ratio = std::max(worst_ratio, here / std::max(around, 1e-4));
      ++rows_checked;
    }
  }
  EXPECT_GT(rows_checked, 500);
  EXPECT_LT(worst_ratio, 3.0) << "a row-aligned step in the fog";
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Looking down through the fog towards a low sun (flat ground, the sun 8° up straight ahead, the camera 45°
// down): the fog's in-scattered light is the sky's at the ray's own angle to the sun, some 50° here, so it
// brightens gently towards the sun across each row (1.22× the median at most). Fails on the code before (a
// column 8× the row's median down the middle of the picture): the fog took the sky's colour at the horizon
// under the ray, 8° from the sun (its elevation), inside the sun's forward-scattering glow.
TEST(AtmosphereGLTest, HeightFogSeenFromAboveHasNoColumnOfSunGlow) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const int n = 257;
  Heightfield flat(n, n, 20.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) flat.at(i, j) = 100.0f;
  flat.updateRange();
  const FogAlone r =
      renderFogAlone(std::move(flat), {1000.0, 900.0, 2560.0}, -45.0, directionFromAngles(90, 8));
  ASSERT_FALSE(r.fogged.empty());
  const FrameSettings& fs = r.fs;
  const std::vector<float>&fogged = r.fogged, &clear = r.clear;
  testing::saveLinearForInspection("fog_towards_sun", fogged, fs.width_px, fs.height_px);
  // The fog's added red (the glow's colour) across rows in the lower half, all on the ground.
  double worst = 0.0;
  for (int y = fs.height_px / 2; y < fs.height_px; y += 10) {
    std::vector<double> row;
    for (int x = 0; x < fs.width_px; ++x) {
      const std::size_t k = (std::size_t(y) * std::size_t(fs.width_px) + std::size_t(x)) * 3;
      ASSERT_GT(clear[k] + clear[k + 1] + clear[k + 2], 0.0f) << "not ground at " << x << ", " << y;
      row.push_back(double(fogged[k]) - double(clear[k]));
    }
    std::vector<double> sorted = row;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    ASSERT_GT(median, 0.0);
    worst = std::max(worst, *std::max_element(row.begin(), row.end()) / median);
  }
  EXPECT_LT(worst, 1.5) << "a column of the sun's glow in the fog";
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
