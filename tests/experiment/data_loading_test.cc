#include "idcal/experiment/data_loading.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "idcal/core/error.h"
#include "test_support.h"
#include "idcal/data/csv_reader.h"

namespace idcal {
namespace {

namespace fs = std::filesystem;
using testing_util::kSeriesA;
using testing_util::kSeriesD;
const std::string& kDialect = testing_util::kLandgrafDialect;
const std::string& kRoot = testing_util::kSourceDir;

constexpr double kDeg = M_PI / 180.0;

using testing_util::ExpectInputError;

void ExpectYamlError(const std::string& yaml, int line, const std::string& field,
                     const std::string& fragment) {
  ExpectInputError([&] { ParseDataDialect(yaml, "d.yaml"); }, "d.yaml", line, field, fragment);
}

const std::string kMinimal =
    "joints: {columns: [a1, a2]}\n"
    "position: {columns: [px, py, pz], unit: m}\n";

TEST(ParseDataDialectTest, ReadsEveryKey) {
  const DataDialect d = ParseDataDialect(
      "delimiter: \"\\t\"\n"
      "decimal: \",\"\n"
      "quote: \"'\"\n"
      "skip_rows: 3\n"
      "comment: \"//\"\n"
      "id: pose\n"
      "joints: {columns: [a1, a2, a3], unit: deg}\n"
      "position: {columns: [px, py, pz], unit: m}\n"
      "orientation: {columns: [qx, qy, qz, qw], convention: quaternion_xyzw, optional: true}\n"
      "position_std: {columns: [sx, sy, sz], unit: m, optional: true}\n"
      "orientation_std: {columns: [sa, sb, sc], unit: deg}\n"
      "extras:\n"
      "  - {name: temperature, column: T}\n"
      "  - {name: humidity, column: H, optional: true}\n",
      "d.yaml");
  EXPECT_EQ(d.source, "d.yaml");
  EXPECT_EQ(d.delimiter, "\t");
  EXPECT_EQ(d.decimal, ",");
  EXPECT_EQ(d.quote, "'");
  EXPECT_EQ(d.skip_rows, 3);
  EXPECT_EQ(d.comment, "//");
  EXPECT_EQ(d.id, "pose");
  EXPECT_EQ(d.joints.columns, (std::vector<std::string>{"a1", "a2", "a3"}));
  EXPECT_EQ(d.joints.unit, AngleUnit::kDegree);
  EXPECT_EQ(d.position.unit, LengthUnit::kMetre);
  EXPECT_EQ(d.orientation.convention, ParseRotationConvention("quaternion_xyzw"));
  EXPECT_TRUE(d.orientation.optional);
  EXPECT_EQ(d.position_std.unit, LengthUnit::kMetre);
  EXPECT_TRUE(d.position_std.optional);
  EXPECT_EQ(d.orientation_std.unit, AngleUnit::kDegree);
  EXPECT_FALSE(d.orientation_std.optional);
  ASSERT_EQ(d.extras.size(), 2u);
  EXPECT_EQ(d.extras[1].name, "humidity");
  EXPECT_EQ(d.extras[1].column, "H");
  EXPECT_TRUE(d.extras[1].optional);
  // Defaults: comma, point, double quote, no preamble, row numbers as ids, mm and rad.
  const DataDialect m = ParseDataDialect(kMinimal, "d.yaml");
  EXPECT_EQ(m.delimiter, ",");
  EXPECT_EQ(m.decimal, ".");
  EXPECT_EQ(m.quote, "\"");
  EXPECT_EQ(m.id, "");
  EXPECT_EQ(m.joints.unit, AngleUnit::kRadian);
  EXPECT_TRUE(m.orientation.columns.empty());
  EXPECT_TRUE(m.extras.empty());
}

TEST(ParseDataDialectTest, BadKeysAndValuesNameLineAndKey) {
  ExpectYamlError(kMinimal + "delimeter: \";\"\n", 3, "delimeter", "unknown key 'delimeter'");
  ExpectYamlError(kMinimal +
                      "orientation:\n  columns: [a, b, c]\n  convention: intrinsic_xyz\n"
                      "  units: deg\n",
                  6, "orientation.units", "unknown key 'units'");
  ExpectYamlError("joints: {columns: [a1], unit: grad}\nposition: {columns: [x, y, z]}\n", 1,
                  "joints.unit", "rad, deg");
  ExpectYamlError(kMinimal + "decimal: \";\"\n", 3, "decimal", "valid: ., ,");
  ExpectYamlError(kMinimal + "delimiter: \";;\"\n", 3, "delimiter", "one character");
  ExpectYamlError(kMinimal + "skip_rows: -1\n", 3, "skip_rows", "out of bounds");
  ExpectYamlError(kMinimal + "orientation: {columns: [a, b, c], convention: xyz}\n", 3,
                  "orientation.convention", "intrinsic_<axes>");
  ExpectYamlError(kMinimal + "orientation: {columns: [a, b, c]}\n", 3, "orientation",
                  "missing required key 'convention'");
  ExpectYamlError(kMinimal + "orientation:\n  columns: [a, b, c]\n  convention: quaternion_wxyz\n",
                  4, "orientation", "quaternion_wxyz takes 4 columns, got 3");
  ExpectYamlError(kMinimal + "position_std: {columns: [a, b]}\n", 3, "position_std.columns",
                  "exactly 3");
  ExpectYamlError("position: {columns: [x, y, z]}\n", 1, "", "missing required key 'joints'");
  ExpectYamlError(kMinimal + "extras:\n  - {name: meas_t, column: T}\n", 4, "extras[0].name",
                  "idcal's own columns");
  ExpectYamlError(kMinimal + "extras:\n  - {column: T}\n", 4, "extras[0]",
                  "missing required key 'name'");
  // Checks across keys point at the key that clashes.
  ExpectYamlError(kMinimal + "decimal: \",\"\ndelimiter: \",\"\n", 3, "decimal", "delimiter");
  ExpectYamlError(
      "joints: {columns: [a1, a2]}\n"
      "position:\n"
      "  columns: [px, a2, pz]\n",
      3, "position.columns[1]", "already read by joints.columns[1]");
  ExpectYamlError(kMinimal + "extras:\n  - {name: t, column: T}\n  - {name: t, column: U}\n", 5,
                  "extras[1].name", "already named by extras[0]");
  ExpectYamlError("", 0, "", "empty");
  ExpectYamlError("[a, b]\n", 1, "", "map");
  ExpectInputError([] { LoadDataDialect("/nonexistent/d.yaml"); }, "/nonexistent/d.yaml", 0, "",
                   "");
}

class LoadPoseTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("idcal_data_loading_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(LoadPoseTableTest, WithoutADialectReadsIdcalsCsv) {
  const std::string ur10 = kRoot + "/data/ur10/ur10_laser_tracker.csv";
  const PoseDataset data = LoadPoseTable(ur10, "");
  const PoseDataset direct = ReadPoseCsv(ur10);
  EXPECT_EQ(data.NumPoses(), 60);
  EXPECT_EQ(data.ids, direct.ids);
  EXPECT_EQ(data.q, direct.q);
}

TEST_F(LoadPoseTableTest, WithADialectConvertsAndReportsBothFiles) {
  const std::string dialect = Write("d.yaml", kMinimal + "delimiter: \";\"\ndecimal: \",\"\n");
  const std::string csv = Write("raw.csv", "a1;a2;px;py;pz\n0,5;0;1,5;0,25;-2\n");
  const PoseDataset data = LoadPoseTable(csv, dialect);
  ASSERT_EQ(data.NumPoses(), 1);
  EXPECT_EQ(data.source, csv);
  EXPECT_EQ(data.q(0, 0), 0.5);
  EXPECT_EQ(data.measured.row(0), Eigen::RowVector3d(1500, 250, -2000));
  const std::string bad_csv = Write("bad.csv", "a1;a2;px;py\n0;0;1;2\n");
  ExpectInputError([&] { LoadPoseTable(bad_csv, dialect); }, bad_csv, 1, "pz", "missing column");
  const std::string bad_dialect = Write("bad.yaml", kMinimal + "length_unit: m\n");
  ExpectInputError([&] { LoadPoseTable(csv, bad_dialect); }, bad_dialect, 3, "length_unit",
                   "unknown key");
}

// --- The Landgraf et al. (2021) data with the shipped dialect
// -------------------------------------

TEST(LandgrafDataTest, BothSeriesLoadWithOneDialect) {
  const DataDialect dialect = LoadDataDialect(kDialect);
  const PoseDataset a = ReadDialectCsv(kSeriesA, dialect);
  ASSERT_EQ(a.NumPoses(), 11911);
  EXPECT_EQ(a.NumJoints(), 6);
  EXPECT_EQ(a.lines.front(), 2);
  EXPECT_EQ(a.lines.back(), 11912);
  EXPECT_EQ(a.ids.front(), 1);
  EXPECT_EQ(a.ids.back(), 11911);
  EXPECT_FALSE(a.position_std.has_value());
  EXPECT_FALSE(a.orientation_std.has_value());
  ASSERT_TRUE(a.orientation.has_value());
  ASSERT_EQ(a.extra_names, std::vector<std::string>{"temperature"});
  EXPECT_GE(a.extra.col(0).minCoeff(), 22.9);
  EXPECT_LE(a.extra.col(0).maxCoeff(), 23.7);
  // The first data row of Series A, as written in the file (decimal commas, deg).
  EXPECT_DOUBLE_EQ(a.q(0, 0), -1.5708);
  EXPECT_DOUBLE_EQ(a.q(0, 3), -1.5708);
  EXPECT_DOUBLE_EQ(a.q(0, 5), 0.0);
  EXPECT_DOUBLE_EQ(a.measured(0, 0), 2361.9831);
  EXPECT_DOUBLE_EQ(a.measured(0, 1), -1368.5474);
  EXPECT_DOUBLE_EQ(a.measured(0, 2), 119.39713);
  EXPECT_DOUBLE_EQ(a.extra(0, 0), 23.6800003051758);
  const Eigen::Matrix3d first = (Eigen::AngleAxisd(-90.409151 * kDeg, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(-59.885105 * kDeg, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(-90.887438 * kDeg, Eigen::Vector3d::UnitZ()))
                                    .toRotationMatrix();
  const Eigen::MatrixXd& o = *a.orientation;
  EXPECT_TRUE(Eigen::Quaterniond(o(0, 0), o(0, 1), o(0, 2), o(0, 3))
                  .toRotationMatrix()
                  .isApprox(first, 1e-12));

  const PoseDataset d = LoadPoseTable(kSeriesD, kDialect);
  ASSERT_EQ(d.NumPoses(), 632);
  EXPECT_EQ(d.NumJoints(), 6);
  ASSERT_TRUE(d.orientation.has_value());
  ASSERT_TRUE(d.position_std.has_value());
  ASSERT_TRUE(d.orientation_std.has_value());
  ASSERT_EQ(d.extra_names, std::vector<std::string>{"temperature"});
  EXPECT_GE(d.extra.col(0).minCoeff(), 20.7);
  EXPECT_LE(d.extra.col(0).maxCoeff(), 20.9);
  // First row: std x 0,00095905 mm, std rx 0,00094925 deg; last row q1 written 2,40E-05.
  EXPECT_DOUBLE_EQ((*d.position_std)(0, 0), 0.00095905);
  EXPECT_DOUBLE_EQ((*d.orientation_std)(0, 0), 0.00094925 * kDeg);
  EXPECT_DOUBLE_EQ(d.q(631, 0), 2.40e-05);
  EXPECT_GT(d.position_std->minCoeff(), 0.0);
  EXPECT_LT(d.position_std->maxCoeff(), 0.1);  // tracker standard deviations: micrometres
}

// Nominal UR10 (CB3) flange rotation: prod_i Rz(q_i) Rx(alpha_i), standard DH.
Eigen::Quaterniond Ur10FlangeRotation(const Eigen::VectorXd& q) {
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 6; ++i) {
    r = r * Eigen::AngleAxisd(q(i), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return r;
}

// Rotation angle of a unit quaternion [deg], robust near 0 and 180 deg.
double AngleDeg(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) / kDeg;
}

struct Agreement {
  long pairs = 0;
  double median = 0, rms = 0, max = 0;  // of |angle(meas) - angle(fk)| [deg]
};

// For every pair of the given rows: the rotation angle between the two measured orientations
// against the one between the two nominal flange rotations. With R_meas = R_ib R_fk R_tool for
// constant R_ib and R_tool, R_meas_i^T R_meas_j = R_tool^T (R_fk_i^T R_fk_j) R_tool has the same
// angle as R_fk_i^T R_fk_j, whatever the two constants are.
Agreement CompareRelativeAngles(const PoseDataset& data, int step) {
  std::vector<Eigen::Quaterniond> meas, fk;
  for (int i = 0; i < data.NumPoses(); i += step) {
    const Eigen::MatrixXd& o = *data.orientation;
    meas.emplace_back(o(i, 0), o(i, 1), o(i, 2), o(i, 3));
    fk.push_back(Ur10FlangeRotation(data.q.row(i).transpose()));
  }
  std::vector<double> gaps;
  double sum_sq = 0;
  for (size_t i = 0; i < meas.size(); ++i) {
    for (size_t j = i + 1; j < meas.size(); ++j) {
      const double gap =
          std::abs(AngleDeg(meas[i].conjugate() * meas[j]) - AngleDeg(fk[i].conjugate() * fk[j]));
      gaps.push_back(gap);
      sum_sq += gap * gap;
    }
  }
  Agreement result;
  result.pairs = static_cast<long>(gaps.size());
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  result.median = gaps[gaps.size() / 2];
  result.rms = std::sqrt(sum_sq / gaps.size());
  result.max = *std::max_element(gaps.begin(), gaps.end());
  return result;
}

Agreement Report(const std::string& what, const Agreement& a) {
  std::printf("%-34s %7ld pairs  |d angle| median %.4f  rms %.4f  max %.4f deg\n", what.c_str(),
              a.pairs, a.median, a.rms, a.max);
  return a;
}

// The dialect's convention (intrinsic xyz, deg) makes the measured orientations move as the
// nominal flange does; the nominal kinematics themselves are off by about 0.1 deg (joint-level
// geometric errors and compliance), which bounds the agreement. Extrinsic xyz on the same
// columns, the convention of the Goal roll/pitch/yaw columns, misses by degrees.
TEST(LandgrafOrientationTest, DialectConventionMatchesTheKinematicsAndExtrinsicXyzDoesNot) {
  DataDialect dialect = LoadDataDialect(kDialect);
  ASSERT_EQ(RotationConventionToString(dialect.orientation.convention), "intrinsic_xyz");
  DataDialect wrong = dialect;
  wrong.orientation.convention = ParseRotationConvention("extrinsic_xyz");
  struct Series {
    std::string name, path;
    int step;  // every step-th pose (Series A: a sample of 596 of 11,911)
  };
  for (const Series& series : {Series{"Series D", kSeriesD, 1}, Series{"Series A", kSeriesA, 20}}) {
    const Agreement right =
        Report(series.name + " intrinsic_xyz",
               CompareRelativeAngles(ReadDialectCsv(series.path, dialect), series.step));
    const Agreement off =
        Report(series.name + " extrinsic_xyz",
               CompareRelativeAngles(ReadDialectCsv(series.path, wrong), series.step));
    EXPECT_GT(right.pairs, 150000) << series.name;
    EXPECT_LT(right.median, 0.1) << series.name;
    EXPECT_LT(right.rms, 0.15) << series.name;
    EXPECT_LT(right.max, 0.5) << series.name;
    EXPECT_GT(off.median, 3 * right.median) << series.name;
    EXPECT_GT(off.rms, 1.5) << series.name;
    EXPECT_GT(off.rms, 10 * right.rms) << series.name;
  }
}

}  // namespace
}  // namespace idcal
