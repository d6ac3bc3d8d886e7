// Private: the factories of the LOD methods, one per file.
#pragma once

#include <memory>

#include "krajina/core/lod.h"

namespace krajina {

std::unique_ptr<LodMethod> makeReferenceLod();

}  // namespace krajina
