// Private: the factories of the LOD methods, one per file.
#pragma once

#include <memory>

#include "krajina/core/lod.h"

namespace krajina {

std::unique_ptr<LodMethod> makeReferenceLod();
std::unique_ptr<LodMethod> makeCdlodLod();
std::unique_ptr<LodMethod> makeGeoMipMapLod();
std::unique_ptr<LodMethod> makeRingsLod();
std::unique_ptr<LodMethod> makeRoamLod();
std::unique_ptr<LodMethod> makeClipmapLod();
std::unique_ptr<LodMethod> makeRusticLod();

}  // namespace krajina
