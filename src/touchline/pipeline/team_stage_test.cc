#include "touchline/pipeline/team_stage.h"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>

namespace touchline {
namespace {

struct Person {
  cv::Scalar shirt;
  int team;  // 0, 1, -1 = referee.
};

const std::vector<Person>& People() {
  static const std::vector<Person> people = {
      {{40, 40, 210}, 0}, {{40, 40, 210}, 0}, {{40, 40, 210}, 0}, {{200, 90, 30}, 1},
      {{200, 90, 30}, 1}, {{200, 90, 30}, 1}, {{0, 230, 250}, -1}};
  return people;
}

// Grass with each person as a shirt over dark shorts, and the track stage's
// output as it would be: one row per person, track id = person + 1.
FrameWork Frame(int f) {
  FrameWork w;
  w.frame.index = f;
  w.frame.time_ms = f * 40.0;
  w.frame.image = cv::Mat(360, 640, CV_8UC3, cv::Scalar(50, 140, 60));
  w.detected = true;
  for (size_t i = 0; i < People().size(); ++i) {
    const Box box{40.0 + 80 * i + f, 100.0 + 10 * (i % 3), 24, 60};
    const cv::Rect r(int(box.x_px), int(box.y_px), int(box.w_px), int(box.h_px));
    cv::rectangle(w.frame.image, cv::Rect(r.x, r.y, r.width, int(0.55 * r.height)),
                  People()[i].shirt, cv::FILLED);
    cv::rectangle(
        w.frame.image,
        cv::Rect(r.x, r.y + int(0.55 * r.height), r.width, r.height - int(0.55 * r.height)),
        cv::Scalar(30, 30, 30), cv::FILLED);
    w.people.push_back({box, 0.9f, Role::kPerson, 0});
    TrackingRow row;
    row.frame = f;
    row.track_id = static_cast<track_id_t>(i + 1);
    row.box = box;
    w.rows.push_back(row);
    w.row_person.push_back(static_cast<int>(i));
  }
  return w;
}

TEST(TeamStage, NominalTwoKitsAndTheRefereeApartAfterTheFit) {
  TeamStageOptions o;
  o.fit_samples = 30;
  o.fit_min_frames = 5;
  TeamStage stage(o);
  int fitted_at = -1;
  std::map<track_id_t, TrackingRow> last;
  for (int f = 0; f < 12; ++f) {
    FrameWork w = Frame(f);
    ASSERT_TRUE(stage.Process(w));
    if (stage.fitted_now()) fitted_at = f;
    if (f < 4) {
      for (const auto& r : w.rows) EXPECT_EQ(r.role, Role::kPerson);  // No team colours yet.
    }
    for (const auto& r : w.rows) last[r.track_id] = r;
  }
  EXPECT_EQ(fitted_at, 4);  // 7 samples a frame: 30 by frame 4, the 5th frame.
  ASSERT_TRUE(stage.model());
  const std::string a = last[1].team, b = last[4].team;
  EXPECT_FALSE(a.empty());
  EXPECT_FALSE(b.empty());
  EXPECT_NE(a, b);
  for (size_t i = 0; i < People().size(); ++i) {
    const TrackingRow& r = last[static_cast<track_id_t>(i + 1)];
    if (People()[i].team < 0) {
      EXPECT_EQ(r.role, Role::kReferee);
      EXPECT_TRUE(r.team.empty());
    } else {
      EXPECT_EQ(r.role, Role::kPlayer) << i;
      EXPECT_EQ(r.team, People()[i].team == 0 ? a : b) << i;
    }
  }
  // A removed track forgets its vote; a carried frame (not detected) keeps
  // the others' labels without measuring colours.
  FrameWork carried = Frame(12);
  carried.detected = false;
  carried.removed_tracks = {1};
  ASSERT_TRUE(stage.Process(carried));
  EXPECT_EQ(carried.rows[0].role, Role::kPerson);
  EXPECT_EQ(carried.rows[3].team, b);
}

// The warm-up keeps nothing: a warmed-up stage gathers, fits and labels
// exactly as a fresh one.
TEST(TeamStage, WarmUpLeavesTheFitAndTheLabelsAsTheyWere) {
  TeamStageOptions o;
  o.fit_samples = 30;
  o.fit_min_frames = 5;
  TeamStage fresh(o), warmed(o);
  warmed.WarmUp();
  EXPECT_FALSE(warmed.model());
  for (int f = 0; f < 8; ++f) {
    FrameWork a = Frame(f), b = Frame(f);
    ASSERT_TRUE(fresh.Process(a));
    ASSERT_TRUE(warmed.Process(b));
    EXPECT_EQ(fresh.fitted_now(), warmed.fitted_now()) << f;
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (size_t r = 0; r < a.rows.size(); ++r) {
      EXPECT_EQ(a.rows[r].team, b.rows[r].team) << f << " " << r;
      EXPECT_EQ(a.rows[r].role, b.rows[r].role) << f << " " << r;
    }
  }
  ASSERT_TRUE(warmed.model());
  EXPECT_EQ(warmed.model()->team_count, fresh.model()->team_count);
}

TEST(TeamStage, InvalidInputNamesTheField) {
  TeamStageOptions o;
  o.fit_samples = 2;
  EXPECT_NE(o.Validate().error().message.find("team_fit_samples"), std::string::npos);
  o = {};
  o.fit_min_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("team_fit_min_frames"), std::string::npos);
  EXPECT_TRUE(TeamStageOptions{}.Validate());
}

}  // namespace
}  // namespace touchline
