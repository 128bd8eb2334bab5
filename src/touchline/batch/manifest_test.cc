// The batch manifest: both forms, relative paths, and each bad input named.
#include "touchline/batch/manifest.h"

#include <gtest/gtest.h>

#include <fstream>

#include "touchline/testing/test_data.h"

namespace touchline::batch {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(Manifest, CsvWithRelativePathsQuotedOptionsAndOptionalColumns) {
  const fs::path dir = testing::TempDir();
  fs::create_directories(dir / "videos");
  Write(dir / "videos" / "a.mp4", "x");
  Write(dir / "videos" / "b.mp4", "y");
  Write(dir / "calib.json", "{}");
  Write(dir / "season.csv",
        "id,video,calibration,options\n"
        "md01,videos/a.mp4,calib.json,--max-frames 40 --mode realtime\n"
        "md02," +
            (dir / "videos" / "b.mp4").string() + ",,\"--fatigue-early-s \"\"0:60\"\"\"\n");
  auto m = ReadManifest(dir / "season.csv");
  ASSERT_TRUE(m) << m.error().ToString();
  ASSERT_EQ(m->matches.size(), 2u);
  EXPECT_EQ(m->matches[0].id, "md01");
  EXPECT_EQ(m->matches[0].video, dir / "videos" / "a.mp4");  // Relative to the manifest.
  EXPECT_EQ(m->matches[0].calibration, dir / "calib.json");
  EXPECT_EQ(m->matches[0].options,
            (std::vector<std::string>{"--max-frames", "40", "--mode", "realtime"}));
  EXPECT_TRUE(m->matches[1].calibration.empty());
  EXPECT_EQ(m->matches[1].options, (std::vector<std::string>{"--fatigue-early-s", "0:60"}));
  EXPECT_EQ(m->matches[1].line, 3);

  // Only id and video are required.
  Write(dir / "min.csv", "id,video\nx,videos/a.mp4\n");
  auto min = ReadManifest(dir / "min.csv");
  ASSERT_TRUE(min) << min.error().ToString();
  EXPECT_TRUE(min->matches[0].options.empty());
}

TEST(Manifest, JsonArrayOrObjectWithOptionsAsStringOrList) {
  const fs::path dir = testing::TempDir();
  Write(dir / "a.mp4", "x");
  Write(dir / "m.json",
        R"({"matches": [{"id": "one", "video": "a.mp4", "options": ["--max-frames", "10"]},
                        {"id": "two", "video": "a.mp4", "options": "--no-videos"}]})");
  auto m = ReadManifest(dir / "m.json");
  ASSERT_TRUE(m) << m.error().ToString();
  ASSERT_EQ(m->matches.size(), 2u);
  EXPECT_EQ(m->matches[0].options, (std::vector<std::string>{"--max-frames", "10"}));
  EXPECT_EQ(m->matches[1].options, (std::vector<std::string>{"--no-videos"}));
  Write(dir / "list.json", R"([{"id": "one", "video": "a.mp4"}])");
  ASSERT_TRUE(ReadManifest(dir / "list.json"));
}

TEST(Manifest, BadInputIsNamed) {
  const fs::path dir = testing::TempDir();
  Write(dir / "a.mp4", "x");
  auto error_of = [&](const std::string& name, const std::string& text) {
    Write(dir / name, text);
    auto m = ReadManifest(dir / name);
    EXPECT_FALSE(m) << name;
    return m ? std::string() : m.error().message;
  };
  EXPECT_NE(error_of("dup.csv", "id,video\nm,a.mp4\nm,a.mp4\n").find("appears twice"),
            std::string::npos);
  EXPECT_NE(error_of("slash.csv", "id,video\n../x,a.mp4\n").find("field 'id'"), std::string::npos);
  EXPECT_NE(error_of("dot.csv", "id,video\n.hidden,a.mp4\n").find("must not start with '.'"),
            std::string::npos);
  const std::string missing = error_of("missing.csv", "id,video\nm,nope.mp4\n");
  EXPECT_NE(missing.find("missing.csv:2"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nope.mp4"), std::string::npos) << missing;
  EXPECT_NE(
      error_of("out.csv", "id,video,options\nm,a.mp4,--out /tmp/x\n").find("--out is set by batch"),
      std::string::npos);
  EXPECT_NE(error_of("col.csv", "id,video,colour\nm,a.mp4,red\n").find("unknown column 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of("novideo.csv", "id\nm\n").find("video"), std::string::npos);
  EXPECT_NE(error_of("empty.csv", "id,video\n").find("no matches"), std::string::npos);
  EXPECT_NE(
      error_of("quote.csv", "id,video,options\nm,a.mp4,\"--mode \"\"realtime\"\n").find("quote"),
      std::string::npos);
  EXPECT_NE(error_of("bad.json", R"({"games": []})").find("'matches'"), std::string::npos);
  EXPECT_NE(error_of("noid.json", R"([{"video": "a.mp4"}])").find("'id' is missing"),
            std::string::npos);
  auto none = ReadManifest(dir / "does-not-exist.csv");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace touchline::batch
