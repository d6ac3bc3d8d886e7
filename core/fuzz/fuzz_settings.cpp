// libFuzzer harness for the settings parser (parseSettings): any text gives Settings or an Error with a
// position, never a crash or hang; parsed settings also evaluate their [sun] without crashing.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "krajina/core/settings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> warnings;
  auto settings = krajina::parseSettings(text, "fuzz.toml", warnings);
  if (settings) (void)krajina::sunSource(settings->sun);
  return 0;
}
