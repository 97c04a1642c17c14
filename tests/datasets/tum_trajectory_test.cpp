// readTumTrajectory / writeTumTrajectory: the TUM scripts' reading rules, evo-compatible writing,
// and one clear "file:line" error per kind of bad row.
#include "datasets/tum_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::datasets {
namespace {

std::string writeFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// The InputError readTumTrajectory throws for `content`; fails the test if nothing is thrown.
core::InputError readError(const std::string& content, const TrajectoryReadOptions& opt = {}) {
  const std::string path = writeFile(testing::makeTempDir("traj"), "t.txt", content);
  try {
    readTumTrajectory(path, opt);
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << content;
  return core::InputError("", "");
}

core::Trajectory readContent(const std::string& content, const TrajectoryReadOptions& opt = {}) {
  return readTumTrajectory(writeFile(testing::makeTempDir("traj"), "t.txt", content), opt);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ReadTumTrajectory, CommasAndTabsAreSeparators) {
  const core::Trajectory t = readContent(
      "1.5,1,2,3,0,0,0,1\n"
      "2.5\t4\t5\t6\t0\t0\t0\t1\n"
      "3.5, 7 ,\t8 9,0 0 0 1\t\n");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].stamp, 1.5);
  EXPECT_EQ(t[1].pose.translation(), core::Vec3(4, 5, 6));
  EXPECT_EQ(t[2].pose.translation(), core::Vec3(7, 8, 9));
}

TEST(ReadTumTrajectory, CommentsBlankLinesAndCrlfAreSkipped) {
  const core::Trajectory t = readContent(
      "# ground truth trajectory\n"
      "\n"
      "   \t\n"
      "  # indented comment\n"
      "1305031449.7996 1.2334 -0.0113 1.6941 0.7907 0.4393 -0.1770 -0.3879\r\n"
      "\r\n"
      "1305031449.8096 1.2334 -0.0111 1.6939 0.7911 0.4393 -0.1768 -0.3872");  // no final \n
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1305031449.7996);  // exact: both are the nearest double to the text
  EXPECT_EQ(t[1].stamp, 1305031449.8096);
  EXPECT_EQ(t[1].pose.translation(), core::Vec3(1.2334, -0.0111, 1.6939));
}

TEST(ReadTumTrajectory, LaterDuplicateStampWinsAndOutputIsSorted) {
  const core::Trajectory t = readContent(
      "2 0 0 0 0 0 0 1\n"
      "1 1 0 0 0 0 0 1\n"
      "2 5 0 0 0 0 0 1\n");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1.0);
  EXPECT_EQ(t[1].stamp, 2.0);
  EXPECT_EQ(t[1].pose.translation().x(), 5.0);
}

TEST(ReadTumTrajectory, QuaternionIsNormalised) {
  const core::Trajectory t = readContent(
      "1 0 0 0 0 0 0 2\n"
      "2 0 0 0 1 1 1 1\n"
      "3 0 0 0 0 0 3 4\n");
  for (const auto& p : t) {
    EXPECT_NEAR(p.pose.quaternion().norm(), 1.0, 1e-15);
    EXPECT_TRUE(p.pose.isValid(1e-12));
  }
  EXPECT_TRUE(t[0].pose.rotation().isIdentity(1e-15));
  const Eigen::Quaterniond q1 = t[1].pose.quaternion();
  EXPECT_NEAR(q1.x(), 0.5, 1e-15);
  EXPECT_NEAR(q1.w(), 0.5, 1e-15);
  const Eigen::Quaterniond q2 = t[2].pose.quaternion();  // (0, 0, 3, 4) / 5
  EXPECT_NEAR(q2.z(), 0.6, 1e-15);
  EXPECT_NEAR(q2.w(), 0.8, 1e-15);
}

TEST(ReadTumTrajectory, ErrorsNameFileAndLine) {
  const std::string header = "# comment\n\n";  // so the bad row is on line 4
  const std::string good = "1 0 0 0 0 0 0 1\n";
  struct Case {
    std::string row, what;
  };
  const Case cases[] = {
      {"2 0 abc 0 0 0 0 1", "column 3 is not a number: 'abc'"},
      {"2 0 0 0 0 0 0 1x", "column 8 is not a number: '1x'"},
      {"2 0 0 0 0 0 0", "expected 8 columns (timestamp tx ty tz qx qy qz qw), found 7"},
      {"2 0 0 0 0 0 0 1 0", "expected 8 columns (timestamp tx ty tz qx qy qz qw), found 9"},
      {"2 0 0 nan 0 0 0 1", "non-finite value in pose"},
      {"2 0 0 0 0 0 0 inf", "non-finite value in pose"},
      {"2 0 0 0 0 0 0 0", "quaternion is all zero"},
  };
  for (const Case& c : cases) {
    const core::InputError e = readError(header + good + c.row + "\n" + good);
    EXPECT_EQ(e.where().substr(e.where().rfind(':')), ":4") << c.row;
    EXPECT_EQ(std::string(e.what()), e.where() + ": " + c.what) << c.row;
  }
}

TEST(ParseTumPose, SevenValuesInTheRowOrderQuaternionNormalised) {
  const core::SE3 p = parseTumPose("0.1, -0.2\t0.3 0 0 0.7071068 0.7071068", "--opt");
  EXPECT_NEAR(p.translation().x(), 0.1, 1e-15);
  EXPECT_NEAR(p.translation().z(), 0.3, 1e-15);
  // 90 deg about z: x -> y.
  EXPECT_NEAR((p.rotation() * core::Vec3::UnitX() - core::Vec3::UnitY()).norm(), 0.0, 1e-7);
  EXPECT_NEAR(p.rotation().determinant(), 1.0, 1e-12);
  const std::pair<const char*, const char*> bad[] = {
      {"0 0 0 0 0 1", "expected 7 values (tx ty tz qx qy qz qw), found 6"},
      {"0 0 0 0 0 0 1 2", "expected 7 values (tx ty tz qx qy qz qw), found 8"},
      {"0 0 x 0 0 0 1", "column 3 is not a number: 'x'"},
      {"0 0 0 nan 0 0 1", "non-finite value in pose"},
      {"0 0 0 0 0 0 0", "quaternion is all zero"},
  };
  for (const auto& [text, what] : bad) {
    try {
      parseTumPose(text, "--opt");
      ADD_FAILURE() << "no error for " << text;
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("--opt: ") + what) << text;
    }
  }
}

TEST(ReadTumTrajectory, MissingAndEmptyFiles) {
  const std::string dir = testing::makeTempDir("traj");
  try {
    readTumTrajectory(dir + "/absent.txt");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), dir + "/absent.txt");
    EXPECT_EQ(std::string(e.what()), dir + "/absent.txt: cannot open file (missing or unreadable)");
  }
  for (const std::string content : {"", "# only a comment\n\n"}) {
    const core::InputError e = readError(content);
    EXPECT_EQ(std::string(e.what()), e.where() + ": no poses in trajectory file");
  }
}

TEST(ReadTumTrajectory, SkipInvalidRowsDropsThemOnly) {
  TrajectoryReadOptions opt;
  opt.skip_invalid_rows = true;
  const core::Trajectory t = readContent(
      "1 0 0 0 0 0 0 1\n"
      "2 nan 0 0 0 0 0 1\n"
      "3 0 0 0 0 0 0 0\n"
      "4 1 0 0 0 0 0 1\n",
      opt);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1.0);
  EXPECT_EQ(t[1].stamp, 4.0);
  // Malformed rows are still errors, and a file of invalid rows only has no poses.
  EXPECT_NE(std::string(readError("1 0 0 0 0 0 0 one\n", opt).what()).find("not a number"),
            std::string::npos);
  EXPECT_NE(std::string(readError("1 0 0 0 0 0 0 0\n", opt).what()).find("no poses"),
            std::string::npos);
}

// A seeded trajectory with TUM-like stamps and arbitrary rotations.
core::Trajectory randomTrajectory(int n) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  core::Trajectory t;
  double stamp = 1305031453.359684;
  for (int i = 0; i < n; ++i) {
    stamp += 0.01 + 0.05 * (u(rng) + 1.0);  // irregular, full-precision stamps
    Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    t.push_back(stamp, core::SE3(q, core::Vec3(10 * u(rng), 10 * u(rng), 10 * u(rng))));
  }
  return t;
}

TEST(WriteTumTrajectory, RoundTripIsBitExactInStampsAndNanometreInPoses) {
  const core::Trajectory t = randomTrajectory(500);
  const std::string path = testing::makeTempDir("traj") + "/out.txt";
  writeTumTrajectory(path, t, "round trip");
  const core::Trajectory r = readTumTrajectory(path);
  ASSERT_EQ(r.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_EQ(r[i].stamp, t[i].stamp) << i;
    // Values have 9 decimals: translation within half a unit of the last digit (5e-10 m).
    EXPECT_LE((r[i].pose.translation() - t[i].pose.translation()).cwiseAbs().maxCoeff(), 1e-9);
    // Quaternion components: 5e-10 rounding each, plus renormalisation (|q_i| * |q . e| <=
    // 1e-9): at most 1.5e-9.
    const Eigen::Quaterniond a = r[i].pose.quaternion(), b = t[i].pose.quaternion();
    EXPECT_LE((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(), 1.5e-9) << i;
    // Angle through the log (arccos near 1 cannot resolve angles below ~2e-8 rad).
    EXPECT_LE(core::logSO3(r[i].pose.rotation().transpose() * t[i].pose.rotation()).norm(), 4e-9)
        << i;
  }
}

TEST(WriteTumTrajectory, LinesAreStrictEightColumnRows) {
  const core::Trajectory t = randomTrajectory(50);
  const std::string text = formatTumTrajectory(t, "header text");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::vector<std::string> ls = lines(text);
  ASSERT_EQ(ls.size(), t.size() + 1);
  EXPECT_EQ(ls[0], "# header text");
  for (std::size_t i = 1; i < ls.size(); ++i) {
    const std::string& l = ls[i];
    EXPECT_EQ(l.find("  "), std::string::npos) << l;
    EXPECT_EQ(l.find('\t'), std::string::npos) << l;
    EXPECT_NE(l.front(), ' ');
    EXPECT_NE(l.back(), ' ');
    int spaces = 0;
    for (char c : l) spaces += c == ' ';
    EXPECT_EQ(spaces, 7) << l;
    // At least 6 decimals for the stamp, exactly 9 for each value.
    const std::size_t dot = l.find('.'), sp = l.find(' ');
    EXPECT_GE(sp - dot - 1, 6u) << l;
    std::istringstream fields(l.substr(sp + 1));
    for (std::string v; fields >> v;) EXPECT_EQ(v.size() - v.find('.') - 1, 9u) << v;
  }
  // Without a header there is no comment line, and an empty trajectory gives an empty file.
  EXPECT_EQ(lines(formatTumTrajectory(t)).size(), t.size());
  EXPECT_EQ(formatTumTrajectory(core::Trajectory()), "");
}

TEST(WriteTumTrajectory, StampFormatting) {
  EXPECT_EQ(formatStamp(1305031453.359684), "1305031453.359684");
  EXPECT_EQ(formatStamp(0.0), "0.000000");
  EXPECT_EQ(formatStamp(1.5), "1.500000");
  EXPECT_EQ(formatStamp(0.033333), "0.033333");
  // More decimals only when 6 do not read back to the same double.
  EXPECT_EQ(std::strtod(formatStamp(1.0 / 3.0).c_str(), nullptr), 1.0 / 3.0);
  EXPECT_EQ(formatTumLine({2.0, core::SE3()}),
            "2.000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 "
            "1.000000000");
}

}  // namespace
}  // namespace tessera::datasets
