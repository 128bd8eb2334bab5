#include "touchline/detect/model_card.h"

#include <cmath>

#include <gtest/gtest.h>

namespace touchline {
namespace {

TEST(ModelCard, NominalSoccerCard) {
  auto json = ParseJson(R"({
    "name": "soccer-v8", "layout": "yolov8", "input_size": [1280, 736],
    "classes": ["ball", "goalkeeper", "player", "referee"],
    "min_score": {"ball": 0.05}
  })");
  ASSERT_TRUE(json.has_value());
  auto card = ParseModelCard(*json, "soccer.json");
  ASSERT_TRUE(card.has_value()) << card.error().ToString();
  EXPECT_EQ(card->layout, ModelLayout::kYoloV8);
  EXPECT_EQ(card->input_width_px, 1280);
  EXPECT_EQ(card->class_roles, (std::vector<Role>{Role::kBall, Role::kGoalkeeper, Role::kPlayer,
                                                  Role::kReferee}));
  ASSERT_EQ(card->class_min_score.size(), 4u);
  EXPECT_FLOAT_EQ(card->class_min_score[0], 0.05f);
  EXPECT_TRUE(std::isnan(card->class_min_score[1]));
  EXPECT_EQ(card->resize, ResizeMode::kLetterboxCentered);
  EXPECT_TRUE(card->swap_rb);
}

TEST(ModelCard, NominalExplicitRolesAndYoloxDefaults) {
  auto json = ParseJson(R"({"layout": "yolox", "classes": ["person", "car", "sports ball"],
                            "roles": {"person": "person", "sports ball": "ball"}})");
  auto card = ParseModelCard(*json, "x.json");
  ASSERT_TRUE(card.has_value()) << card.error().ToString();
  EXPECT_EQ(card->class_roles, (std::vector<Role>{Role::kPerson, Role::kUnknown, Role::kBall}));
  EXPECT_EQ(card->resize, ResizeMode::kLetterbox);
  EXPECT_DOUBLE_EQ(card->scale, 1.0);
  EXPECT_FALSE(card->swap_rb);
  EXPECT_EQ(card->ball_head_stride, 0);
  auto with_head = ParseJson(R"({"layout": "yolox", "classes": ["ball", "player"], "ball_head_stride": 8})");
  auto head_card = ParseModelCard(*with_head, "h.json");
  ASSERT_TRUE(head_card.has_value()) << head_card.error().ToString();
  EXPECT_EQ(head_card->ball_head_stride, 8);
}

TEST(ModelCard, InvalidInputNamesField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({})", "'classes'"},
      {R"({"classes": []})", "'classes'"},
      {R"({"classes": ["a"], "layout": "yolov9"})", "'layout'"},
      {R"({"classes": ["a"], "input_size": [100, 64]})", "input_size"},
      {R"({"classes": ["a"], "roles": {"b": "player"}})", "'b' is not in 'classes'"},
      {R"({"classes": ["a"], "roles": {"a": "striker"}})", "roles.a"},
      {R"({"classes": ["a"], "mean": [1, 2]})", "'mean'"},
      {R"({"classes": ["a"], "std": [1, 0, 1]})", "'std'"},
      {R"({"classes": ["a"], "min_score": {"a": 2}})", "min_score.a"},
      {R"({"classes": ["a"], "swap_rb": "yes"})", "swap_rb"},
      {R"({"classes": ["ball"], "ball_head_stride": -8})", "ball_head_stride"},
      {R"({"classes": ["ball"], "ball_head_stride": "8"})", "ball_head_stride"},
      {R"({"classes": ["player"], "ball_head_stride": 8})", "no class has the ball role"},
      {R"([1, 2])", "object"},
  };
  for (const auto& [text, expected] : cases) {
    auto json = ParseJson(text);
    ASSERT_TRUE(json.has_value());
    auto card = ParseModelCard(*json, "bad.json");
    ASSERT_FALSE(card.has_value()) << text;
    EXPECT_NE(card.error().message.find(expected), std::string::npos) << card.error().message;
    EXPECT_NE(card.error().message.find("bad.json"), std::string::npos);
  }
  EXPECT_EQ(ReadModelCard("/nonexistent/card.json").error().code, ErrorCode::kNotFound);
}

TEST(ModelCard, BuiltInCocoCard) {
  const ModelCard coco = CocoCard();
  ASSERT_EQ(coco.NumClasses(), 80);
  EXPECT_EQ(coco.class_names[32], "sports ball");
  EXPECT_EQ(coco.class_roles[0], Role::kPerson);
  EXPECT_EQ(coco.class_roles[32], Role::kBall);
  EXPECT_EQ(coco.class_roles[2], Role::kUnknown);
  EXPECT_TRUE(coco.Validate().has_value());
}

TEST(ModelLayout, StringRoundTrip) {
  for (auto l : {ModelLayout::kAuto, ModelLayout::kYolox, ModelLayout::kYoloV5,
                 ModelLayout::kYoloV8, ModelLayout::kDarknet}) {
    EXPECT_EQ(ModelLayoutFromString(ToString(l)).value(), l);
  }
  EXPECT_EQ(ModelLayoutFromString("yolo11").value(), ModelLayout::kYoloV8);
  for (auto m : {ResizeMode::kLetterbox, ResizeMode::kLetterboxCentered, ResizeMode::kStretch}) {
    EXPECT_EQ(ResizeModeFromString(ToString(m)).value(), m);
  }
  EXPECT_EQ(RoleFromClassName("Football"), Role::kBall);
  EXPECT_EQ(RoleFromClassName("goalkeeper"), Role::kGoalkeeper);
  EXPECT_FALSE(RoleFromClassName("car").has_value());
}

}  // namespace
}  // namespace touchline
