// libFuzzer target: idcal's YAML reader (ParseYaml, idcal/yaml/yaml_reader.h) with its default
// limits. The whole input is the text. A tree that parses is written with ToYamlText (block depth
// 0, 1 and 3), which "reads back to an equal tree" (idcal/core/config_node.h), and read back
// (fuzz_support.h: TreeDifference). Two known findings are skipped (IDCAL_FUZZ_YAML_KNOWN=1
// checks them anyway):
//   - a plain scalar with empty text (what ParseYaml makes of a tagged empty node such as "!t"):
//     ToYamlText writes it as nothing, so "[x, !t]" comes back as "[x, ]", one item;
//   - a key longer than 250 bytes: written as an implicit key, with control characters escaped
//     (\x01 is 4 characters), it can pass YAML's 1024-character limit on implicit keys, and
//     ParseYaml refuses the text ("illegal map value").
// Cost guard: the round trip runs when the tree's text (block depth 0) is at most
// kRoundTripBytes. ParseYaml reads ~1.3 us a byte under ASan (yaml-cpp's scanner), a few
// kilobytes of aliases and empty items write as 30+ kB, and reading that back three times took
// ~0.1-0.7 s an input. The parse itself, limits included, runs on every input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.h"
#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/yaml/yaml_reader.h"

namespace {

constexpr size_t kRoundTripBytes = 16 * 1024;

// Whether the tree holds a scalar (or key) of a known finding (see above).
bool HasKnownCase(const idcal::ConfigNode& node) {
  if (node.IsScalar()) {
    return !node.quoted() && node.text().empty();
  }
  for (const idcal::ConfigNode& item : node.items()) {
    if (HasKnownCase(item)) return true;
  }
  for (const auto& entry : node.entries()) {
    if (entry.key.size() > 250 || HasKnownCase(entry.value)) return true;
  }
  return false;
}

bool CheckKnownCases() {
  static const bool on = [] {
    const char* v = std::getenv("IDCAL_FUZZ_YAML_KNOWN");
    return v != nullptr && std::string(v) == "1";
  }();
  return on;
}

// `text` is ToYamlText(tree, block_depth).
void CheckRoundTrip(const idcal::ConfigNode& tree, int block_depth, const std::string& text) {
  idcal::ConfigNode again;
  try {
    again = idcal::ParseYaml(text, "round-trip.yaml");
  } catch (const idcal::InputError& e) {
    idcal_fuzz::Finding("ToYamlText(block_depth " + std::to_string(block_depth) +
                        ") output is refused by ParseYaml: " + e.what() + "\n--- text: " +
                        idcal_fuzz::Quoted(text, 600));
  }
  const std::string d = idcal_fuzz::TreeDifference(tree, again);
  if (!d.empty()) {
    idcal_fuzz::Finding("ParseYaml/ToYamlText(block_depth " + std::to_string(block_depth) +
                        ") round trip changed the tree: " + d + "\n--- text: " +
                        idcal_fuzz::Quoted(text, 600));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const idcal::ConfigNode tree = idcal::ParseYaml(idcal_fuzz::AsString(data, size), "fuzz.yaml");
    if (idcal_fuzz::OraclesOn() && (CheckKnownCases() || !HasKnownCase(tree))) {
      const std::string flat = idcal::ToYamlText(tree, 0);
      if (flat.size() <= kRoundTripBytes) {
        CheckRoundTrip(tree, 0, flat);
        for (int depth : {1, 3}) CheckRoundTrip(tree, depth, idcal::ToYamlText(tree, depth));
      }
    }
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}
