#include "touchline/math/state_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace touchline {
namespace {

struct Sample {
  int id = 0;
  double x = 0;
  std::optional<float> score;
};

TEST(StateIo, RoundTripIsBitForBit) {
  StateWriter out;
  out.Section("first");
  const double tricky = std::nextafter(0.1, 1.0);  // Not exact in any short decimal.
  out.Pod(tricky);
  out.Pod(std::numeric_limits<double>::quiet_NaN());
  out.PodVector(std::vector<Sample>{{1, 2.5, 0.75f}, {2, -1e-300, std::nullopt}});
  out.PodMap(std::unordered_map<int, double>{{3, 0.3}, {1, 0.1}, {2, 0.2}});
  out.String("name");
  cv::Mat gray(3, 5, CV_8UC1);
  cv::randu(gray, 0, 255);
  out.Mat(gray(cv::Rect(1, 1, 3, 2)));  // Not continuous: copied.
  out.Mat(cv::Mat());
  out.Section("second");
  out.Pod(std::optional<int>(7));

  StateReader in(out.bytes(), "test");
  in.Section("first");
  double a = 0, nan = 0;
  in.Pod(&a);
  in.Pod(&nan);
  EXPECT_EQ(a, tricky);
  EXPECT_TRUE(std::isnan(nan));
  std::vector<Sample> samples;
  in.PodVector(&samples);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].x, -1e-300);
  EXPECT_EQ(samples[0].score, 0.75f);
  EXPECT_FALSE(samples[1].score);
  std::map<int, double> map;
  in.PodMap(&map);
  EXPECT_EQ(map, (std::map<int, double>{{1, 0.1}, {2, 0.2}, {3, 0.3}}));
  std::string name;
  in.String(&name);
  EXPECT_EQ(name, "name");
  cv::Mat m, empty;
  in.Mat(&m);
  in.Mat(&empty);
  ASSERT_EQ(m.size(), cv::Size(3, 2));
  EXPECT_EQ(cv::norm(m, gray(cv::Rect(1, 1, 3, 2)), cv::NORM_INF), 0);
  EXPECT_TRUE(empty.empty());
  in.Section("second");
  std::optional<int> seven;
  in.Pod(&seven);
  EXPECT_EQ(seven, 7);
  in.End();
  EXPECT_TRUE(in.status()) << in.status().error().message;
}

TEST(StateIo, AnotherLayoutIsRefusedNamingTheSection) {
  StateWriter out;
  out.Section("tracker");
  out.Pod(int32_t{5});
  {
    StateReader in(out.bytes(), "ck.bin");
    in.Section("tracker");
    int64_t wider = 0;  // A field that changed type.
    in.Pod(&wider);
    ASSERT_FALSE(in.status());
    EXPECT_NE(in.status().error().message.find("ck.bin: state section 'tracker'"),
              std::string::npos)
        << in.status().error().message;
    EXPECT_NE(in.status().error().message.find("4 bytes where 8 were expected"), std::string::npos);
  }
  {
    StateReader in(out.bytes(), "ck.bin");
    in.Section("ball");
    EXPECT_FALSE(in.status());
    EXPECT_NE(in.status().error().message.find("section 'tracker' where 'ball' was expected"),
              std::string::npos);
  }
  {
    StateReader in(std::string_view(out.bytes()).substr(0, out.bytes().size() - 2), "ck.bin");
    in.Section("tracker");
    int32_t v = 0;
    in.Pod(&v);
    EXPECT_FALSE(in.status());
    EXPECT_NE(in.status().error().message.find("truncated"), std::string::npos);
  }
  {
    StateReader in(out.bytes(), "ck.bin");
    in.Section("tracker");
    in.End();  // A value left unread.
    EXPECT_FALSE(in.status());
    EXPECT_NE(in.status().error().message.find("left over"), std::string::npos);
  }
}

}  // namespace
}  // namespace touchline
