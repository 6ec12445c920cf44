// libFuzzer target: model bundles (CompensationModel::Load, idcal/pipeline/compensation_model.h).
//
// Each process copies two real bundles made by this build's `idcal fit` (scripts/fuzz.sh makes
// them in build-fuzz/fuzz-bundles/{paper,fast}; IDCAL_FUZZ_BUNDLE_DIR overrides the place) into
// a scratch directory /dev/shm/idcal-fuzz-bundle-<pid>/. For each input one file of a scratch
// copy is replaced by the input, the bundle is loaded, and the file is put back.
//
// Input layout: SELECTOR REST. SELECTOR bit 7 picks the bundle (1: paper = configs/ur10_paper.yaml,
// gbdt with ID-DE; 0: fast = bayesian_ridge without ID-DE), bits 0-2 the mode:
//   0, 1  REST is bundle.json as it is (most mutations stop at the digest check);
//   2, 3  REST is bundle.json, and when it parses as a JSON object its `files` hashes and its
//         `digest` are recomputed (the digest is the FNV-1a 64 hash of the one-line JSON text of
//         everything but the digest: ParseJson + ToJsonText + Fnv1a64Hex, all public), so edits
//         in canonical form reach the checks behind the digest and the re-fit;
//   4     REST is training_poses.csv; bundle.json's hash, pose count and digest are fixed up;
//   5     REST is check.csv; bundle.json's hash, check_rows and digest are fixed up;
//   6, 7  REST is training_poses.csv / check.csv as it is (stops at the file hash).
// Cost guard: in the fix-up modes a pipeline integer above 500 (n_estimators, samples,
// max_iterations, ...) skips the input; such a bundle is slow to load by design, not a bug.
// A bundle that loads is asked for one prediction.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "idcal/core/config_node.h"
#include "idcal/core/error.h"
#include "idcal/core/hash.h"
#include "idcal/core/json_reader.h"
#include "idcal/data/csv_reader.h"
#include "idcal/pipeline/compensation_model.h"

namespace fs = std::filesystem;

namespace {

constexpr char kBundle[] = "bundle.json";
constexpr char kTraining[] = "training_poses.csv";
constexpr char kCheck[] = "check.csv";

struct Bundle {
  std::string dir;                            // the scratch copy
  std::map<std::string, std::string> files;   // name -> original bytes
};

Bundle* bundles[2] = {nullptr, nullptr};  // [0] fast, [1] paper
std::string scratch_root;

void RemoveScratch() {
  if (scratch_root.empty()) return;
  std::error_code ignored;
  fs::remove_all(scratch_root, ignored);
}

// bundle.json with `files` hashes set for `contents`, optional counts, and the digest recomputed.
// Returns `json` unchanged when it is not a JSON object.
std::string FixUp(const std::string& json, const std::map<std::string, std::string>& contents,
                  const std::map<std::string, long long>& counts) {
  idcal::ConfigNode root;
  try {
    root = idcal::ParseJson(json, "fixup");
  } catch (const idcal::InputError&) {
    return json;
  }
  if (!root.IsMap()) return json;
  if (idcal::ConfigNode* files = root.Find("files"); files != nullptr && files->IsMap()) {
    for (const auto& [name, bytes] : contents) {
      files->Set(name, idcal::ConfigNode::String(idcal::Fnv1a64Hex(bytes)));
    }
  }
  for (const auto& [key, value] : counts) {
    root.Set(key, idcal::ConfigNode::Scalar(std::to_string(value)));
  }
  root.Remove("digest");
  const std::string digest = idcal::Fnv1a64Hex(idcal::ToJsonText(root, 0));
  root.Set("digest", idcal::ConfigNode::String(digest));
  return idcal::ToJsonText(root) + "\n";
}

// Whether some unquoted integer under `node` exceeds `limit`.
bool HasLargeInteger(const idcal::ConfigNode& node, long long limit) {
  if (node.IsScalar()) {
    if (node.quoted() || node.Classify() != idcal::ScalarClass::kInt) return false;
    const std::string& t = node.text();
    const size_t digits = t.size() - ((t[0] == '-' || t[0] == '+') ? 1 : 0);
    return digits > 18 || std::llabs(std::atoll(t.c_str())) > limit;
  }
  for (const idcal::ConfigNode& item : node.items()) {
    if (HasLargeInteger(item, limit)) return true;
  }
  for (const auto& entry : node.entries()) {
    if (HasLargeInteger(entry.value, limit)) return true;
  }
  return false;
}

bool TooCostly(const std::string& json) {
  try {
    const idcal::ConfigNode root = idcal::ParseJson(json, "guard");
    const idcal::ConfigNode* pipeline = root.IsMap() ? root.Find("pipeline") : nullptr;
    return pipeline != nullptr && HasLargeInteger(*pipeline, 500);
  } catch (const idcal::InputError&) {
    return false;
  }
}

long long DataLines(const std::string& csv) {
  long long lines = 0;
  std::istringstream in(csv);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (header) {
      header = false;
      continue;
    }
    ++lines;
  }
  return lines;
}

Bundle* Prepare(const std::string& source, const std::string& name) {
  auto* b = new Bundle;
  b->dir = scratch_root + "/" + name;
  fs::create_directories(b->dir);
  if (!fs::is_directory(source)) {
    std::fprintf(stderr, "fuzz_bundle: no bundle at %s: make it with this build's idcal fit "
                 "(scripts/fuzz.sh fuzz_bundle does) or set IDCAL_FUZZ_BUNDLE_DIR\n",
                 source.c_str());
    std::abort();
  }
  for (const auto& entry : fs::directory_iterator(source)) {
    if (!entry.is_regular_file()) continue;
    const std::string file = entry.path().filename().string();
    b->files[file] = idcal_fuzz::ReadFile(entry.path().string());
    idcal_fuzz::WriteFile(b->dir + "/" + file, b->files[file]);
  }
  // The digest recomputation must reproduce the digest idcal fit wrote, and the copy must load.
  const idcal::ConfigNode original = idcal::ParseJson(b->files[kBundle], source + "/bundle.json");
  const idcal::ConfigNode fixed = idcal::ParseJson(FixUp(b->files[kBundle], {}, {}), "fixed");
  if (original.Find("digest") == nullptr ||
      original.Find("digest")->text() != fixed.Find("digest")->text()) {
    std::fprintf(stderr, "fuzz_bundle: recomputing the digest of %s does not give the stored "
                 "one; the fix-up modes would not get past the digest check\n", source.c_str());
    std::abort();
  }
  try {
    idcal::CompensationModel::Load(b->dir);
  } catch (const idcal::InputError& e) {
    std::fprintf(stderr, "fuzz_bundle: the copy of %s does not load (made by another build?): "
                 "%s\n", source.c_str(), e.what());
    std::abort();
  }
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const char* env = std::getenv("IDCAL_FUZZ_BUNDLE_DIR");
  const std::string root = env != nullptr && *env != '\0' ? env : IDCAL_FUZZ_BUNDLE_DIR;
  scratch_root = "/dev/shm/idcal-fuzz-bundle-" + std::to_string(getpid());
  std::atexit(RemoveScratch);
  bundles[0] = Prepare(root + "/fast", "fast");
  bundles[1] = Prepare(root + "/paper", "paper");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const Bundle& b = *bundles[(data[0] & 0x80) ? 1 : 0];
  const int mode = data[0] & 0x07;
  const std::string rest = idcal_fuzz::AsString(data + 1, size - 1);

  std::map<std::string, std::string> replaced;  // name -> bytes written for this input
  switch (mode) {
    case 0:
    case 1:
      replaced[kBundle] = rest;
      break;
    case 2:
    case 3: {
      std::map<std::string, std::string> contents = {{kTraining, b.files.at(kTraining)},
                                                     {kCheck, b.files.at(kCheck)}};
      replaced[kBundle] = FixUp(rest, contents, {});
      break;
    }
    case 4: {
      long long poses = -1;
      try {
        std::istringstream in(rest);
        poses = idcal::ParsePoseCsv(in, "guess").NumPoses();
      } catch (const idcal::InputError&) {
      }
      std::map<std::string, long long> counts;
      if (poses >= 0) counts["training_poses"] = poses;
      replaced[kTraining] = rest;
      replaced[kBundle] = FixUp(b.files.at(kBundle), {{kTraining, rest}}, counts);
      break;
    }
    case 5:
      replaced[kCheck] = rest;
      replaced[kBundle] =
          FixUp(b.files.at(kBundle), {{kCheck, rest}}, {{"check_rows", DataLines(rest)}});
      break;
    case 6:
      replaced[kTraining] = rest;
      break;
    default:
      replaced[kCheck] = rest;
      break;
  }
  if (mode >= 2 && mode <= 5 && TooCostly(replaced[kBundle])) return 0;

  for (const auto& [name, bytes] : replaced) idcal_fuzz::WriteFile(b.dir + "/" + name, bytes);
  try {
    const idcal::CompensationModel model = idcal::CompensationModel::Load(b.dir);
    const idcal::PoseDataset& training = model.training_poses();
    if (training.NumPoses() > 0) {
      const Eigen::VectorXd q = training.q.row(0).transpose();
      model.Predict(q);
    }
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  for (const auto& [name, bytes] : replaced) {
    (void)bytes;
    idcal_fuzz::WriteFile(b.dir + "/" + name, b.files.at(name));
  }
  return 0;
}
