// libFuzzer target: idcal's JSON reader (ParseJson, idcal/core/json_reader.h). The whole input is
// the text. A tree that parses is written with ToJsonText (one line and indented) and must read
// back to an equal tree (fuzz_support.h: TreeDifference) — skipped for trees holding a number
// that overflows to infinity, which ToJsonText writes as the string "inf" by design.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/core/json_reader.h"

namespace {

bool HasNonFiniteNumber(const idcal::ConfigNode& node) {
  if (node.IsScalar()) {
    double v = 0;
    return !node.quoted() && node.Classify() == idcal::ScalarClass::kDouble &&
           idcal::ParseNumberText(node.text(), &v) && !std::isfinite(v);
  }
  for (const idcal::ConfigNode& item : node.items()) {
    if (HasNonFiniteNumber(item)) return true;
  }
  for (const auto& entry : node.entries()) {
    if (HasNonFiniteNumber(entry.value)) return true;
  }
  return false;
}

void CheckRoundTrip(const idcal::ConfigNode& tree, int indent) {
  const std::string text = idcal::ToJsonText(tree, indent);
  idcal::ConfigNode again;
  try {
    again = idcal::ParseJson(text, "round-trip.json");
  } catch (const idcal::InputError& e) {
    idcal_fuzz::Finding("ToJsonText(indent " + std::to_string(indent) +
                        ") output is refused by ParseJson: " + e.what() + "\n--- text: " +
                        idcal_fuzz::Quoted(text, 600));
  }
  const std::string d = idcal_fuzz::TreeDifference(tree, again);
  if (!d.empty()) {
    idcal_fuzz::Finding("ParseJson/ToJsonText(indent " + std::to_string(indent) +
                        ") round trip changed the tree: " + d + "\n--- text: " +
                        idcal_fuzz::Quoted(text, 600));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const idcal::ConfigNode tree = idcal::ParseJson(idcal_fuzz::AsString(data, size), "fuzz.json");
    if (idcal_fuzz::OraclesOn() && !HasNonFiniteNumber(tree)) {
      CheckRoundTrip(tree, 0);
      CheckRoundTrip(tree, 2);
    }
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}
