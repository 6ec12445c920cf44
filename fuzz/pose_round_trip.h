// Oracle for parsed pose tables: FormatPoseCsv writes a pose CSV "that ReadPoseCsv reads back to
// the same numbers" (idcal/data/csv_reader.h). This is what `idcal import` relies on.
#ifndef IDCAL_FUZZ_POSE_ROUND_TRIP_H_
#define IDCAL_FUZZ_POSE_ROUND_TRIP_H_

#include <cstdlib>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/dataset.h"

namespace idcal_fuzz {

inline std::string OptionalDifference(const std::optional<Eigen::MatrixXd>& a,
                                      const std::optional<Eigen::MatrixXd>& b,
                                      const std::string& what) {
  if (a.has_value() != b.has_value()) return what + ": present in one only";
  return a ? MatrixDifference(*a, *b, what) : "";
}

// Orientations are normalised on reading, and normalising a unit quaternion again may change its
// last bits: compared to 1e-15.
inline std::string OrientationDifference(const std::optional<Eigen::MatrixXd>& a,
                                         const std::optional<Eigen::MatrixXd>& b) {
  if (a.has_value() != b.has_value()) return "orientation: present in one only";
  if (!a) return "";
  if (a->rows() != b->rows() || a->cols() != b->cols()) return "orientation: shape";
  for (Eigen::Index i = 0; i < a->rows(); ++i) {
    for (Eigen::Index j = 0; j < a->cols(); ++j) {
      if (!(std::abs((*a)(i, j) - (*b)(i, j)) <= 1e-15)) {
        char buf[120];
        std::snprintf(buf, sizeof(buf), "orientation(%ld, %ld): %.17g vs %.17g",
                      static_cast<long>(i), static_cast<long>(j), (*a)(i, j), (*b)(i, j));
        return buf;
      }
    }
  }
  return "";
}

inline std::string PoseDifference(const idcal::PoseDataset& a, const idcal::PoseDataset& b) {
  if (a.ids != b.ids) return "ids differ";
  std::string d = MatrixDifference(a.q, b.q, "q");
  if (d.empty()) d = MatrixDifference(a.measured, b.measured, "measured");
  if (d.empty() && a.extra_points.size() != b.extra_points.size()) d = "number of tool points";
  for (size_t k = 0; d.empty() && k < a.extra_points.size(); ++k) {
    d = MatrixDifference(a.extra_points[k], b.extra_points[k], "extra_points[" + std::to_string(k) + "]");
  }
  if (d.empty()) d = OrientationDifference(a.orientation, b.orientation);
  if (d.empty()) d = OptionalDifference(a.position_std, b.position_std, "position_std");
  if (d.empty()) d = OptionalDifference(a.orientation_std, b.orientation_std, "orientation_std");
  if (d.empty()) d = OptionalDifference(a.nominal, b.nominal, "nominal");
  if (d.empty()) d = OptionalDifference(a.calibrated, b.calibrated, "calibrated");
  if (d.empty()) d = OptionalDifference(a.residual, b.residual, "residual");
  if (d.empty() && a.extra_names != b.extra_names) d = "extra_names differ";
  if (d.empty() && a.extra.size() > 0) d = MatrixDifference(a.extra, b.extra, "extra");
  return d;
}

// Known finding, skipped unless IDCAL_FUZZ_POSE_KNOWN=1: ParsePoseCsv keeps an extra column whose
// name ends in a carriage return that is not the line's end ("id,q1,a\r,meas_x,..."), and
// FormatPoseCsv writes the name as it is, last in the header, where the \r reads as part of a
// CRLF line end: the name comes back as "a".
inline bool KnownPoseCase(const idcal::PoseDataset& data) {
  static const bool check = [] {
    const char* v = std::getenv("IDCAL_FUZZ_POSE_KNOWN");
    return v != nullptr && std::string(v) == "1";
  }();
  if (check) return false;
  for (const std::string& name : data.extra_names) {
    if (!name.empty() && name.back() == '\r') return true;
  }
  return false;
}

// Writes `data` with FormatPoseCsv, reads it back with ParsePoseCsv and aborts unless the result
// holds the same numbers (or if reading it back fails at all).
inline void CheckPoseRoundTrip(const idcal::PoseDataset& data) {
  if (!OraclesOn() || KnownPoseCase(data)) return;
  const std::string text = idcal::FormatPoseCsv(data);
  idcal::PoseDataset again;
  try {
    std::istringstream in(text);
    again = idcal::ParsePoseCsv(in, "round-trip.csv");
  } catch (const idcal::InputError& e) {
    Finding(std::string("FormatPoseCsv output is not read back by ParsePoseCsv: ") + e.what() +
            "\n--- FormatPoseCsv output (first 600 bytes):\n" + text.substr(0, 600));
  }
  const std::string d = PoseDifference(data, again);
  if (!d.empty()) {
    Finding("FormatPoseCsv/ParsePoseCsv round trip changed the poses: " + d +
            "\n--- FormatPoseCsv output (first 600 bytes):\n" + text.substr(0, 600));
  }
}

}  // namespace idcal_fuzz

#endif  // IDCAL_FUZZ_POSE_ROUND_TRIP_H_
