// crazyflie::LogToc: name lookup and the on-disk cache by CRC (a corrupt or mismatching file is ignored, never
// trusted).
#include "crazyflie/log_toc.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace skyshield::crazyflie {
namespace {

std::vector<crtp::LogTocItem> Items() {
  return {{0, crtp::LogVariableType::kFloat, "stateEstimate", "x"},
          {1, crtp::LogVariableType::kFloat, "stateEstimate", "vx"},
          {7, crtp::LogVariableType::kUint8, "sim", "collided"}};
}

class LogTocCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("skyshield_toc_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST(LogTocTest, FindsVariablesByFullName) {
  const LogToc toc(0x1234, Items());
  ASSERT_TRUE(toc.Find("stateEstimate.vx").has_value());
  EXPECT_EQ(toc.Find("stateEstimate.vx")->id, 1);
  EXPECT_EQ(toc.Find("sim.collided")->type, crtp::LogVariableType::kUint8);
  EXPECT_FALSE(toc.Find("stateEstimate.y").has_value());
  EXPECT_FALSE(toc.Find("stateEstimate").has_value());
}

TEST_F(LogTocCacheTest, RoundTripsThroughTheCacheFileOfItsCrc) {
  const LogToc toc(0xDEADBEEF, Items());
  std::string error;
  ASSERT_TRUE(toc.Save(dir_.string(), &error)) << error;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "log_toc_deadbeef.txt"));
  const auto loaded = LogToc::Load(dir_.string(), 0xDEADBEEF, 3, &error);
  ASSERT_TRUE(loaded.has_value()) << error;
  EXPECT_EQ(loaded->crc(), 0xDEADBEEFu);
  ASSERT_EQ(loaded->size(), 3u);
  EXPECT_EQ(loaded->Find("sim.collided")->id, 7);
  EXPECT_EQ(loaded->Find("stateEstimate.x")->type, crtp::LogVariableType::kFloat);
}

TEST_F(LogTocCacheTest, AnotherCrcOrCountIsNotCached) {
  const LogToc toc(0x1, Items());
  ASSERT_TRUE(toc.Save(dir_.string(), nullptr));
  std::string error;
  EXPECT_FALSE(LogToc::Load(dir_.string(), 0x2, 3, &error).has_value());
  EXPECT_NE(error.find("not cached"), std::string::npos) << error;
  EXPECT_FALSE(LogToc::Load(dir_.string(), 0x1, 4, &error).has_value());
  EXPECT_NE(error.find("count differs"), std::string::npos) << error;
}

TEST_F(LogTocCacheTest, CorruptFilesAreIgnored) {
  std::filesystem::create_directories(dir_);
  const std::string path = LogToc::CachePath(dir_.string(), 0x5);
  const std::vector<std::string> bad = {
      "",                                                      // empty
      "something else 1 5 1\n0 7 a.b\n",                       // wrong magic
      "skyshield-log-toc 2 5 1\n0 7 a.b\n",                    // unknown version
      "skyshield-log-toc 1 5 2\n0 7 a.b\n",                    // truncated
      "skyshield-log-toc 1 5 1\n0 9 a.b\n",                    // unknown log type
      "skyshield-log-toc 1 5 1\n0 7 nodot\n",                  // no group
      "skyshield-log-toc 1 5 1\n65535 7 a.b\n",                // the memory id is no TOC id
      "skyshield-log-toc 1 5 1\n0 -1 a.b\n",                   // negative type
  };
  for (const std::string& text : bad) {
    std::ofstream(path) << text;
    std::string error;
    const uint16_t count = 1;
    EXPECT_FALSE(LogToc::Load(dir_.string(), 0x5, count, &error).has_value()) << text;
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace skyshield::crazyflie
