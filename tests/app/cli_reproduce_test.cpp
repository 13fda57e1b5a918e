#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/analysis/reproduction.h"
#include "tests/support/run_process.h"

namespace hybridarm {
namespace {

namespace fs = std::filesystem;
using test::runProcess;

const std::vector<std::string> kFigures{"fig5a", "fig5b", "fig6",   "fig7",
                                        "fig8",  "fig9",  "fig10a", "fig10b"};

/// Width and height from a PNG's IHDR chunk; {0, 0} if the file is not a PNG.
std::pair<std::uint32_t, std::uint32_t> pngSize(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> h{};
  in.read(reinterpret_cast<char*>(h.data()), h.size());
  const std::array<unsigned char, 8> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature.begin(), signature.end(), h.begin())) return {0, 0};
  const auto be32 = [&](std::size_t o) {
    return (std::uint32_t{h[o]} << 24) | (std::uint32_t{h[o + 1]} << 16) |
           (std::uint32_t{h[o + 2]} << 8) | h[o + 3];
  };
  return {be32(16), be32(20)};
}

class ReproduceCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hybridarm-reproduce-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReproduceCommand, WritesEightCsvAndEightPngOfTheDocumentedSize) {
  const auto r = runProcess({HYBRIDARM_CLI, "reproduce", "--out", dir_.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& id : kFigures) {
    const auto csv = dir_ / (id + ".csv");
    const auto png = dir_ / (id + ".png");
    ASSERT_TRUE(fs::exists(csv)) << id;
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("t [s],q [deg],", 0), 0u) << header;
    EXPECT_NE(header.find("[N m]"), std::string::npos) << header;
    std::size_t rows = 0;
    for (std::string line; std::getline(in, line);) ++rows;
    EXPECT_EQ(rows, 5001u) << id;
    EXPECT_EQ(pngSize(png), std::make_pair(1200u, 700u)) << id;
    EXPECT_GT(fs::file_size(png), 20000u) << id << ": an empty plot compresses far smaller";
  }
  EXPECT_NE(r.out.find("does not hold"), std::string::npos);
  EXPECT_NE(r.out.find("fig7 Qh does not exceed 1.6 Nm"), std::string::npos);
}

TEST_F(ReproduceCommand, JsonSummaryMatchesTheCoreComputation) {
  const auto r = runProcess({HYBRIDARM_CLI, "reproduce", "--out", dir_.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto profile = core::defaultProfile();
  const auto rep = core::reproducePaper(profile.joints.front(), profile.gravity_m_s2);
  ASSERT_EQ(j["claims"].size(), rep.claims.size());
  for (std::size_t i = 0; i < rep.claims.size(); ++i) {
    EXPECT_DOUBLE_EQ(j["claims"][i]["computed_peak"].get<double>(), rep.claims[i].computed_peak);
    EXPECT_EQ(j["claims"][i]["holds"].get<bool>(), rep.claims[i].holds());
  }
  ASSERT_EQ(j["figures"].size(), 8u);
  EXPECT_EQ(j["figures"][3]["id"], "fig7");
  EXPECT_EQ(j["figures"][3]["samples"], 5001);
}

TEST_F(ReproduceCommand, ClaimTableFollowsTheProfile) {
  // A profile with a 10x stronger motor: the printed table must say the motor claim holds.
  auto j = nlohmann::json::parse(core::defaultProfileText());
  j["joints"][0]["drive_train"]["motor_nominal_torque_nm"] = 4.34;
  j["joints"][0]["drive_train"]["motor_peak_torque_nm"] = 8.68;
  fs::create_directories(dir_);
  const auto profile = dir_ / "strong.json";
  std::ofstream(profile) << j.dump();
  const auto r = runProcess({HYBRIDARM_CLI, "reproduce", "--out", (dir_ / "out").string(), "--json",
                             "--profile", profile.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_TRUE(out["claims"][2]["holds"].get<bool>());
  EXPECT_DOUBLE_EQ(out["claims"][2]["limit"].get<double>(), 4.34);
}

TEST_F(ReproduceCommand, MissingOutIsAUsageError) {
  const auto r = runProcess({HYBRIDARM_CLI, "reproduce"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out DIR is required"), std::string::npos) << r.err;
}

TEST_F(ReproduceCommand, OutDirThatCannotBeCreatedIsAUsageError) {
  // A directory below a regular file cannot exist, whatever the user's permissions (CI is root).
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  const auto r =
      runProcess({HYBRIDARM_CLI, "reproduce", "--out", (dir_ / "file" / "sub").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot create the directory"), std::string::npos) << r.err;
}

TEST_F(ReproduceCommand, OutThatIsAFileIsAUsageError) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  const auto r = runProcess({HYBRIDARM_CLI, "reproduce", "--out", (dir_ / "file").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a directory"), std::string::npos) << r.err;
}

TEST_F(ReproduceCommand, InvalidProfileNamesTheField) {
  auto j = nlohmann::json::parse(core::defaultProfileText());
  j["joints"][0]["loads"]["exoskeleton"]["mass_kg"] = -1.0;
  fs::create_directories(dir_);
  const auto profile = dir_ / "bad.json";
  std::ofstream(profile) << j.dump();
  const auto r = runProcess(
      {HYBRIDARM_CLI, "reproduce", "--out", dir_.string(), "--profile", profile.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("joints[0].loads.exoskeleton.mass_kg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "fig5a.csv"));
}

}  // namespace
}  // namespace hybridarm
