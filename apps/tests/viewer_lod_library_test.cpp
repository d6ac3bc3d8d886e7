#include <gtest/gtest.h>

#include "krajina/core/heightfield.h"
#include "viewer_lod_library.h"

namespace krajina::app {
namespace {

Heightfield smallField() {
  Heightfield f(65, 65, 10.0f);
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i) f.at(i, j) = float((i * 7 + j * 3) % 11);
  f.updateRange();
  return f;
}

TEST(LodLibraryTest, SwitchingBackReusesTheBuildAndOtherParametersBuildAgain) {
  const Heightfield field = smallField();
  ResourceCache cache;
  LodLibrary library(cache, {"test-field", "v1"}, field, {});
  auto cdlod = library.get("cdlod");
  ASSERT_TRUE(cdlod.ok()) << cdlod.error().message;
  EXPECT_FALSE(library.lastReused());
  auto geomip = library.get("geomipmap");
  ASSERT_TRUE(geomip.ok());
  auto again = library.get("cdlod");
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(library.lastReused());
  EXPECT_EQ(again->get(), cdlod->get()) << "the same build, not a new one";
  EXPECT_EQ(library.builds(), 2u);

  // Another terrain variant (or build parameters) is another resource.
  LodConfig coarse;
  coarse.blockSize = 17;
  LodLibrary other(cache, {"test-field", "v1"}, field, coarse);
  auto geomip17 = other.get("geomipmap");
  ASSERT_TRUE(geomip17.ok());
  EXPECT_FALSE(other.lastReused());
  EXPECT_NE(geomip17->get(), geomip->get());
}

TEST(LodLibraryTest, TheAdoptedStartingMethodIsReusedAndBadNamesAreErrors) {
  const Heightfield field = smallField();
  ResourceCache cache;
  LodLibrary library(cache, {"test-field", ""}, field, {});
  auto made = makeLodMethod("reference");
  ASSERT_TRUE(made.ok());
  ASSERT_TRUE((*made)->build(field, {}).ok());
  std::shared_ptr<LodMethod> start = std::move(*made);
  library.adopt(start);
  auto reference = library.get("reference");
  ASSERT_TRUE(reference.ok());
  EXPECT_TRUE(library.lastReused());
  EXPECT_EQ(reference->get(), start.get());
  EXPECT_EQ(library.builds(), 0u);
  EXPECT_FALSE(library.get("no-such-method").ok());
}

}  // namespace
}  // namespace krajina::app
