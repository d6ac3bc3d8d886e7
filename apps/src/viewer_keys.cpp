#include "viewer_keys.h"

namespace krajina::app {
namespace {

// Each key has one row: two rows for one key would make the dispatch depend on the table's order.
constexpr bool eachKeyOnce() {
  for (std::size_t i = 0; i < kViewerControls.size(); ++i)
    for (std::size_t j = i + 1; j < kViewerControls.size(); ++j)
      if (kViewerControls[i].key == kViewerControls[j].key) return false;
  return true;
}
static_assert(eachKeyOnce(), "a key appears twice in kViewerControls");
static_assert(kViewerControls.size() == kKeyCount, "every Key has a row in kViewerControls");

}  // namespace

std::string viewerControlsMarkdown() {
  std::string out = "| input | action |\n|---|---|\n";
  for (const ViewerControl& c : kViewerControls) {
    out += "| ";
    out += c.input;
    out += " | ";
    out += c.description;
    out += " |\n";
  }
  return out;
}

}  // namespace krajina::app
