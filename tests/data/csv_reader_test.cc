#include "idcal/data/csv_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"

namespace idcal {
namespace {

constexpr char kSource[] = "test.csv";

PoseDataset Parse(const std::string& text) {
  std::istringstream in(text);
  return ParsePoseCsv(in, kSource);
}

// Parses text and checks that it fails with an InputError at the given line and field whose
// message contains the given fragment.
void ExpectInputError(const std::string& text, int line, const std::string& field,
                      const std::string& fragment) {
  try {
    Parse(text);
    ADD_FAILURE() << "no InputError for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kSource) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

const std::string kHeader = "id,q1,q2,meas_x,meas_y,meas_z\n";

TEST(ParsePoseCsvTest, MinimalFile) {
  const PoseDataset data = Parse(kHeader +
                                 "7,0.1,-0.2,100.5,-20.25,3\n"
                                 "9,1.5,2.5,-1e2,0.5,6.25\n");
  EXPECT_EQ(data.source, kSource);
  ASSERT_EQ(data.NumPoses(), 2);
  ASSERT_EQ(data.NumJoints(), 2);
  EXPECT_EQ(data.ids, (std::vector<long long>{7, 9}));
  EXPECT_EQ(data.lines, (std::vector<int>{2, 3}));
  EXPECT_EQ(data.q(0, 0), 0.1);
  EXPECT_EQ(data.q(0, 1), -0.2);
  EXPECT_EQ(data.q(1, 1), 2.5);
  EXPECT_EQ(data.measured.rows(), 2);
  EXPECT_EQ(data.measured.cols(), 3);
  EXPECT_EQ(data.measured(0, 0), 100.5);
  EXPECT_EQ(data.measured(0, 1), -20.25);
  EXPECT_EQ(data.measured(1, 0), -100.0);
  EXPECT_EQ(data.measured(1, 2), 6.25);
  EXPECT_FALSE(data.nominal.has_value());
  EXPECT_FALSE(data.calibrated.has_value());
  EXPECT_FALSE(data.residual.has_value());
}

TEST(ParsePoseCsvTest, ColumnOrderDoesNotMatterAndExtrasAreIgnored) {
  const PoseDataset a = Parse(
      "id,q1,q2,meas_x,meas_y,meas_z,nominal_x,nominal_y,nominal_z\n"
      "1,0.5,0.25,10,20,30,11,21,31\n");
  const PoseDataset b = Parse(
      "nominal_z,meas_z,comment,q2,nominal_x,id,meas_x,nominal_y,meas_y,q1\n"
      "31,30,hello,0.25,11,1,10,21,20,0.5\n");
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.measured, b.measured);
  ASSERT_TRUE(b.nominal.has_value());
  EXPECT_EQ(*a.nominal, *b.nominal);
  EXPECT_EQ((*b.nominal)(0, 2), 31.0);
  EXPECT_EQ(b.q(0, 0), 0.5);
  EXPECT_EQ(b.measured(0, 1), 20.0);
}

TEST(ParsePoseCsvTest, ToleratesBomCrlfSpacesAndBlankLines) {
  const PoseDataset data = Parse(
      "\xEF\xBB\xBFid , q1,meas_x,meas_y,meas_z\r\n"
      "\r\n"
      " 3 ,\t-9.3571000000000001E-2 , 1,2,3\r\n"
      "   \r\n"
      "4,+0.5,4,5,6\r\n"
      "\r\n"
      "\n");
  ASSERT_EQ(data.NumPoses(), 2);
  EXPECT_EQ(data.NumJoints(), 1);
  EXPECT_EQ(data.ids, (std::vector<long long>{3, 4}));
  EXPECT_EQ(data.lines, (std::vector<int>{3, 5}));
  EXPECT_EQ(data.q(0, 0), -9.3571000000000001E-2);
  EXPECT_EQ(data.q(1, 0), 0.5);
  EXPECT_EQ(data.measured(1, 2), 6.0);
}

TEST(ParsePoseCsvTest, JointCountIsTheLongestRunFromQ1) {
  const PoseDataset data =
      Parse("id,q3,q1,q2,meas_x,meas_y,meas_z,q0,qx\n1,0.3,0.1,0.2,1,2,3,9,9\n");
  ASSERT_EQ(data.NumJoints(), 3);
  EXPECT_EQ(data.q(0, 0), 0.1);
  EXPECT_EQ(data.q(0, 2), 0.3);
}

TEST(ParsePoseCsvTest, AllOptionalGroups) {
  const PoseDataset data = Parse(
      "id,q1,meas_x,meas_y,meas_z,nominal_x,nominal_y,nominal_z,calibrated_x,calibrated_y,"
      "calibrated_z,residual_x,residual_y,residual_z\n"
      "1,0,1,2,3,4,5,6,7,8,9,10,11,12\n");
  ASSERT_TRUE(data.nominal && data.calibrated && data.residual);
  EXPECT_EQ((*data.nominal)(0, 0), 4.0);
  EXPECT_EQ((*data.calibrated)(0, 1), 8.0);
  EXPECT_EQ((*data.residual)(0, 2), 12.0);
}

TEST(ParsePoseCsvTest, FullPoseMultiPointStdsAndExtrasRoundTrip) {
  const PoseDataset data = Parse(
      "id,q1,meas_x,meas_y,meas_z,meas2_x,meas2_y,meas2_z,meas_qw,meas_qx,meas_qy,meas_qz,"
      "meas_std_x,meas_std_y,meas_std_z,meas_std_rx,meas_std_ry,meas_std_rz,temperature,note\n"
      "1,0.5,1,2,3,4,5,6,1.0000004,0,0,0,0.01,0.02,0.03,1e-4,2e-4,3e-4,21.5,warm\n"
      "2,0.6,7,8,9,10,11,12,0,0,0,1,0.01,0.02,0.03,1e-4,2e-4,3e-4,22.25,cold\n");
  ASSERT_EQ(data.NumPoints(), 2);
  EXPECT_EQ(data.Point(1)(1, 2), 12.0);
  ASSERT_TRUE(data.orientation && data.position_std && data.orientation_std);
  // Quaternions are normalised (w, x, y, z).
  EXPECT_EQ((*data.orientation)(0, 0), 1.0);
  EXPECT_EQ((*data.orientation)(1, 3), 1.0);
  EXPECT_EQ((*data.position_std)(0, 2), 0.03);
  EXPECT_EQ((*data.orientation_std)(1, 0), 1e-4);
  // The numeric extra column is kept, the text one is not.
  ASSERT_EQ(data.extra_names, (std::vector<std::string>{"temperature"}));
  EXPECT_EQ(data.FindExtra("temperature"), 0);
  EXPECT_EQ(data.FindExtra("note"), -1);
  EXPECT_EQ(data.extra(1, 0), 22.25);
  const PoseDataset again = Parse(FormatPoseCsv(data));
  EXPECT_EQ(again.measured, data.measured);
  EXPECT_EQ(again.Point(1), data.Point(1));
  EXPECT_EQ(*again.orientation, *data.orientation);
  EXPECT_EQ(*again.position_std, *data.position_std);
  EXPECT_EQ(*again.orientation_std, *data.orientation_std);
  EXPECT_EQ(again.extra_names, data.extra_names);
  EXPECT_EQ(again.extra, data.extra);
  // Subsets and concatenations keep every group.
  const PoseDataset one = data.Subset({1});
  EXPECT_EQ(one.Point(1)(0, 0), 10.0);
  EXPECT_EQ(one.extra(0, 0), 22.25);
  PoseDataset other = data.Subset({0});
  other.ids = {3};
  const PoseDataset both = PoseDataset::Concatenate(one, other);
  ASSERT_EQ(both.NumPoses(), 2);
  EXPECT_EQ(both.NumPoints(), 2);
  EXPECT_EQ(both.extra(1, 0), 21.5);
  ASSERT_TRUE(both.orientation.has_value());
}

TEST(ParsePoseCsvTest, BadQuaternionsAndIncompletePointGroups) {
  ExpectInputError(
      "id,q1,meas_x,meas_y,meas_z,meas_qw,meas_qx,meas_qy,meas_qz\n1,0,1,2,3,0.5,0.5,0.5,0.6\n", 2,
      "meas_qw", "quaternion of norm");
  ExpectInputError("id,q1,meas_x,meas_y,meas_z,meas2_x,meas2_y\n1,0,1,2,3,4,5\n", 1, "meas2_z",
                   "missing column");
  ExpectInputError("id,q1,meas_x,meas_y,meas_z,temperature\n1,0,1,2,3,20\n2,0,1,2,3,warm\n", 3,
                   "temperature", "not a number");
}

TEST(ParsePoseCsvTest, JointLimitIsTwoPi) {
  EXPECT_EQ(Parse(kHeader + "1,6.28,-6.28,0,0,0\n").q(0, 1), -6.28);
  ExpectInputError(kHeader + "1,0.5,0,0,0,0\n2,90,0,0,0,0\n", 3, "q1",
                   "beyond ±2π rad: the file is probably in degrees");
  ExpectInputError(kHeader + "1,0.5,-6.3,0,0,0\n", 2, "q2", "beyond ±2π rad");
}

TEST(ParsePoseCsvTest, EmptyFile) {
  ExpectInputError("", 0, "", "empty");
  ExpectInputError("\n  \r\n\n", 0, "", "empty");
}

TEST(ParsePoseCsvTest, HeaderOnly) {
  ExpectInputError(kHeader, 0, "", "no data rows");
  ExpectInputError(kHeader + "\r\n\n", 0, "", "no data rows");
}

TEST(ParsePoseCsvTest, MissingRequiredColumns) {
  ExpectInputError("q1,q2,meas_x,meas_y,meas_z\n0,0,0,0,0\n", 1, "id", "missing required column");
  ExpectInputError("id,q2,meas_x,meas_y,meas_z\n1,0,0,0,0\n", 1, "q1", "missing required column");
  ExpectInputError("id,q1,q2,meas_x,meas_z\n1,0,0,0,0\n", 1, "meas_y", "missing required column");
  ExpectInputError("id,q1,meas_x,meas_y\n1,0,0,0\n", 1, "meas_z", "missing required column");
  // The header is the first non-blank line.
  ExpectInputError("\n\nid,q1,meas_x,meas_y\n1,0,0,0\n", 3, "meas_z", "missing required column");
}

TEST(ParsePoseCsvTest, GapInJointColumns) {
  ExpectInputError("id,q1,q2,q4,meas_x,meas_y,meas_z\n1,0,0,0,0,0,0\n", 1, "q3", "q4 is present");
}

TEST(ParsePoseCsvTest, IncompleteOptionalGroup) {
  ExpectInputError(
      kHeader.substr(0, kHeader.size() - 1) + ",nominal_x,nominal_z\n1,0,0,0,0,0,0,0\n", 1,
      "nominal_y", "missing column");
  ExpectInputError(kHeader.substr(0, kHeader.size() - 1) + ",residual_y\n1,0,0,0,0,0,0\n", 1,
                   "residual_x", "missing column");
}

TEST(ParsePoseCsvTest, DuplicateHeaderName) {
  ExpectInputError("id,q1,meas_x,meas_y,meas_z,q1\n1,0,0,0,0,0\n", 1, "q1", "duplicate column");
}

TEST(ParsePoseCsvTest, WrongFieldCount) {
  ExpectInputError(kHeader + "1,0,0,0,0,0\n2,0,0,0,0\n", 3, "", "expected 6 fields, got 5");
  ExpectInputError(kHeader + "1,0,0,0,0,0,7\n", 2, "", "expected 6 fields, got 7");
}

TEST(ParsePoseCsvTest, EmptyValue) {
  ExpectInputError(kHeader + "1,0,0,,0,0\n", 2, "meas_x", "empty value");
  ExpectInputError(kHeader + "1,0,0,0,0,  \n", 2, "meas_z", "empty value");
  ExpectInputError(kHeader + " ,0,0,0,0,0\n", 2, "id", "empty value");
}

TEST(ParsePoseCsvTest, NonNumericValue) {
  ExpectInputError(kHeader + "1,0,abc,0,0,0\n", 2, "q2", "not a number: 'abc'");
  ExpectInputError(kHeader + "1,0,0,0,1.5x,0\n", 2, "meas_y", "not a number");
  ExpectInputError(kHeader + "1,0,0,0,1 2,0\n", 2, "meas_y", "not a number");
}

TEST(ParsePoseCsvTest, NonFiniteValue) {
  ExpectInputError(kHeader + "1,nan,0,0,0,0\n", 2, "q1", "non-finite");
  ExpectInputError(kHeader + "1,0,0,inf,0,0\n", 2, "meas_x", "non-finite");
  ExpectInputError(kHeader + "1,0,0,0,0,-Infinity\n", 2, "meas_z", "non-finite");
  ExpectInputError(kHeader + "1,0,0,0,1e999,0\n", 2, "meas_y", "non-finite");
}

TEST(ParsePoseCsvTest, NonFiniteValueInOptionalGroup) {
  ExpectInputError(
      "id,q1,meas_x,meas_y,meas_z,calibrated_x,calibrated_y,calibrated_z\n1,0,0,0,0,0,NaN,0\n", 2,
      "calibrated_y", "non-finite");
}

TEST(ParsePoseCsvTest, ControlCharactersInAColumnNameAreRefused) {
  // Found by fuzz_pose_csv: an extra column named "x\r" (not at the end of the line) was kept,
  // and FormatPoseCsv wrote it last, where reading it back strips the '\r' as a line ending.
  ExpectInputError("id,q1,meas_x,meas_y,meas_z,t\r,u\n1,0,1,2,3,4,5\n", 1, "t\r",
                   "a control character in a column name");
  ExpectInputError(std::string("id,q1,meas_x,meas_y,meas_z,a\0b\n1,0,1,2,3,4\n", 43), 1,
                   std::string("a\0b", 3), "control character");
}

TEST(ParsePoseCsvTest, IdMustBeAnInteger) {
  ExpectInputError(kHeader + "1.5,0,0,0,0,0\n", 2, "id", "not an integer");
  ExpectInputError(kHeader + "x,0,0,0,0,0\n", 2, "id", "not an integer");
  ExpectInputError(kHeader + "99999999999999999999,0,0,0,0,0\n", 2, "id", "out of range");
  EXPECT_EQ(Parse(kHeader + "-12,0,0,0,0,0\n").ids[0], -12);
}

TEST(ParsePoseCsvTest, DuplicateId) {
  ExpectInputError(kHeader + "5,0,0,0,0,0\n6,0,0,0,0,0\n\n5,0,0,0,0,0\n", 5, "id",
                   "duplicate id 5 (first on line 2)");
}

// A stream of one endless line ('a' forever, up to `size` bytes), counting what was read.
class EndlessLine : public std::streambuf {
 public:
  explicit EndlessLine(std::size_t size) : left_(size) {}
  std::size_t consumed = 0;

 protected:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const std::size_t n = std::min(left_, sizeof(chunk_));
    std::fill(chunk_, chunk_ + n, 'a');
    setg(chunk_, chunk_, chunk_ + n);
    left_ -= n;
    consumed += n;
    return traits_type::to_int_type(chunk_[0]);
  }

 private:
  std::size_t left_;
  char chunk_[4096];
};

// Issue 30: the line limit holds while the line is read (a 1 GiB line cost 3 GiB and 19.5 s).
TEST(ParsePoseCsvTest, AnEndlessLineIsRefusedOnceTheLimitIsRead) {
  EndlessLine buffer(std::size_t{256} << 20);
  std::istream in(&buffer);
  try {
    ParsePoseCsv(in, kSource);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(e.message().find("more than 1048576 bytes"), std::string::npos) << e.what();
  }
  EXPECT_LE(buffer.consumed, kMaxTableLineBytes + 8192);
  // Commas: the field count is checked before the line is split.
  ExpectInputError(kHeader + std::string(100000, ',') + "\n", 2, "", "100001 fields (limit 4096)");
}

// Issue 30: columns (a DataFrame's) are never written as CSV text, so a text cell holding a
// newline and a comma cannot add a pose or a field; a column with a role must hold numbers.
TEST(PosesFromColumnsTest, CellsCannotAddRowsAndRoleColumnsMustBeNumbers) {
  const auto numbers = [](const std::string& name, std::vector<double> v) {
    PoseColumn c;
    c.name = name;
    c.numbers = std::move(v);
    return c;
  };
  PoseColumn id;
  id.name = "id";
  id.kind = PoseColumn::kInteger;
  id.integers = {1, 2};
  PoseColumn note;
  note.name = "note";
  note.kind = PoseColumn::kText;
  note.texts = {"x\n999,0.1,0.2,1,2,3,x", "y"};
  std::vector<PoseColumn> columns = {id,
                                     numbers("q1", {0.1, 0.2}),
                                     numbers("q2", {0.3, 0.4}),
                                     numbers("meas_x", {1, 2}),
                                     numbers("meas_y", {3, 4}),
                                     numbers("meas_z", {5, 6}),
                                     numbers("temperature", {20.5, 21}),
                                     note};
  const PoseDataset poses = PosesFromColumns(columns, "frame");
  EXPECT_EQ(poses.NumPoses(), 2);
  EXPECT_EQ(poses.ids, (std::vector<long long>{1, 2}));
  EXPECT_EQ(poses.extra_names, (std::vector<std::string>{"temperature"}));
  EXPECT_EQ(poses.q(1, 1), 0.4);
  EXPECT_EQ(poses.lines, (std::vector<int>{2, 3}));
  // A text joint column is refused naming it, whatever its cells hold.
  std::vector<PoseColumn> text_joint = columns;
  text_joint[2].kind = PoseColumn::kText;
  text_joint[2].texts = {"0.3", "0.4"};
  text_joint[2].dtype = "object";
  try {
    PosesFromColumns(text_joint, "frame");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "q2");
    EXPECT_NE(e.message().find("holds object values"), std::string::npos) << e.what();
  }
  // Unequal lengths and non-finite numbers, named.
  std::vector<PoseColumn> ragged = columns;
  ragged[3].numbers.push_back(7);
  EXPECT_THROW(PosesFromColumns(ragged, "frame"), InputError);
  std::vector<PoseColumn> nan = columns;
  nan[4].numbers[1] = std::nan("");
  try {
    PosesFromColumns(nan, "frame");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "meas_y");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(ReadPoseCsvTest, MissingFile) {
  const std::string path = "/nonexistent/idcal/poses.csv";
  try {
    ReadPoseCsv(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.field(), "");
    EXPECT_NE(e.message().find("cannot open"), std::string::npos);
  }
}

TEST(ReadPoseCsvTest, ReadsFromDiskWithFileNameInErrors) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("idcal_csv_reader_test-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << kHeader << "1,0,0,0,0,0\n2,0,x,0,0,0\n";
  try {
    ReadPoseCsv(path.string());
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "q2");
  }
  std::filesystem::remove(path);
}

TEST(ReadPoseCsvTest, Ur10LaserTrackerFile) {
  const std::string path = std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv";
  const PoseDataset data = ReadPoseCsv(path);
  EXPECT_EQ(data.source, path);
  EXPECT_EQ(data.NumPoses(), 60);
  EXPECT_EQ(data.NumJoints(), 6);
  EXPECT_EQ(data.measured.rows(), 60);
  ASSERT_TRUE(data.nominal && data.calibrated && data.residual);
  EXPECT_EQ(data.nominal->rows(), 60);
  EXPECT_EQ(data.ids.front(), 1);
  EXPECT_EQ(data.ids[1], 4);
  EXPECT_EQ(data.lines.front(), 2);
  EXPECT_EQ(data.lines.back(), 61);
  // Values of the first row, exactly as printed in the file.
  EXPECT_EQ(data.q(0, 0), -0.86272256123136426);
  EXPECT_EQ(data.measured(0, 0), -672.31157399999995);
  EXPECT_EQ((*data.residual)(0, 1), -9.3571000000000001E-2);
  // The README's summary: |meas - nominal| mean 4.66 mm, |meas - calibrated| mean 0.61 mm.
  EXPECT_NEAR((data.measured - *data.nominal).rowwise().norm().mean(), 4.66, 0.005);
  EXPECT_NEAR((data.measured - *data.calibrated).rowwise().norm().mean(), 0.61, 0.005);
}

}  // namespace
}  // namespace idcal
