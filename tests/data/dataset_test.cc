#include "idcal/data/dataset.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/error.h"

namespace idcal {
namespace {

// A data set with rows i = 0..m-1 holding q = (i, 10 i), measured = (i, i + 1, i + 2) and, when
// requested, nominal = measured + 100.
PoseDataset MakeDataset(const std::string& source, std::vector<long long> ids, bool with_nominal,
                        int joints = 2) {
  PoseDataset data;
  data.source = source;
  const int m = static_cast<int>(ids.size());
  data.ids = std::move(ids);
  data.q.resize(m, joints);
  data.measured.resize(m, 3);
  for (int i = 0; i < m; ++i) {
    data.lines.push_back(i + 2);
    for (int j = 0; j < joints; ++j) data.q(i, j) = i * (j == 0 ? 1.0 : 10.0);
    data.measured.row(i) << i, i + 1, i + 2;
  }
  if (with_nominal) data.nominal = data.measured.array() + 100.0;
  return data;
}

TEST(PoseDatasetTest, Counts) {
  const PoseDataset data = MakeDataset("a.csv", {1, 2, 3}, false, 6);
  EXPECT_EQ(data.NumPoses(), 3);
  EXPECT_EQ(data.NumJoints(), 6);
  EXPECT_EQ(PoseDataset().NumPoses(), 0);
}

TEST(PoseDatasetTest, SubsetKeepsGivenOrder) {
  const PoseDataset data = MakeDataset("a.csv", {10, 20, 30, 40}, true);
  const PoseDataset subset = data.Subset({3, 0, 2});
  EXPECT_EQ(subset.source, "a.csv");
  EXPECT_EQ(subset.ids, (std::vector<long long>{40, 10, 30}));
  EXPECT_EQ(subset.lines, (std::vector<int>{5, 2, 4}));
  ASSERT_EQ(subset.q.rows(), 3);
  EXPECT_EQ(subset.q(0, 1), 30.0);
  EXPECT_EQ(subset.q(1, 1), 0.0);
  EXPECT_EQ(subset.measured(2, 2), 4.0);
  ASSERT_TRUE(subset.nominal.has_value());
  EXPECT_EQ((*subset.nominal)(0, 0), 103.0);
  EXPECT_FALSE(subset.calibrated.has_value());
}

TEST(PoseDatasetTest, EmptySubset) {
  const PoseDataset subset = MakeDataset("a.csv", {1, 2}, true).Subset({});
  EXPECT_EQ(subset.NumPoses(), 0);
  EXPECT_EQ(subset.NumJoints(), 2);
  EXPECT_EQ(subset.measured.rows(), 0);
}

TEST(PoseDatasetTest, SubsetRejectsBadIndex) {
  const PoseDataset data = MakeDataset("a.csv", {1, 2}, false);
  EXPECT_THROW(data.Subset({0, 2}), std::out_of_range);
  EXPECT_THROW(data.Subset({-1}), std::out_of_range);
}

TEST(PoseDatasetTest, ConcatenateStacksRows) {
  const PoseDataset a = MakeDataset("a.csv", {1, 2}, true);
  const PoseDataset b = MakeDataset("b.csv", {7, 8, 9}, true);
  const PoseDataset both = PoseDataset::Concatenate(a, b);
  EXPECT_EQ(both.source, "a.csv+b.csv");
  EXPECT_EQ(both.ids, (std::vector<long long>{1, 2, 7, 8, 9}));
  EXPECT_EQ(both.lines, (std::vector<int>{2, 3, 2, 3, 4}));
  ASSERT_EQ(both.NumPoses(), 5);
  EXPECT_EQ(both.q(1, 1), 10.0);
  EXPECT_EQ(both.q(4, 1), 20.0);
  EXPECT_EQ(both.measured(2, 0), 0.0);
  EXPECT_EQ(both.measured(4, 2), 4.0);
  ASSERT_TRUE(both.nominal.has_value());
  EXPECT_EQ(both.nominal->rows(), 5);
  EXPECT_EQ((*both.nominal)(4, 0), 102.0);
}

TEST(PoseDatasetTest, ConcatenateDropsGroupMissingFromOne) {
  const PoseDataset both =
      PoseDataset::Concatenate(MakeDataset("a.csv", {1}, true), MakeDataset("b.csv", {2}, false));
  EXPECT_EQ(both.NumPoses(), 2);
  EXPECT_FALSE(both.nominal.has_value());
}

TEST(PoseDatasetTest, ConcatenateWithEmptyReturnsOther) {
  const PoseDataset b = MakeDataset("b.csv", {5, 6}, true, 3);
  const PoseDataset both = PoseDataset::Concatenate(PoseDataset(), b);
  EXPECT_EQ(both.ids, b.ids);
  EXPECT_EQ(both.NumJoints(), 3);
  EXPECT_TRUE(both.nominal.has_value());
  EXPECT_EQ(PoseDataset::Concatenate(b, PoseDataset()).ids, b.ids);
}

TEST(PoseDatasetTest, ConcatenateRejectsJointCountMismatch) {
  try {
    PoseDataset::Concatenate(MakeDataset("a.csv", {1}, false, 6),
                             MakeDataset("b.csv", {2}, false, 7));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "b.csv");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.field(), "");
    EXPECT_EQ(e.message(), "has 7 joints but a.csv has 6");
  }
}

TEST(PoseDatasetTest, ConcatenateRejectsDuplicateIds) {
  try {
    PoseDataset::Concatenate(MakeDataset("a.csv", {1, 2, 3}, false),
                             MakeDataset("b.csv", {4, 2}, false));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "b.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "id");
    EXPECT_EQ(e.message(), "duplicate id 2 (also in a.csv line 3)");
  }
}

}  // namespace
}  // namespace idcal
