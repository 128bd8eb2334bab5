#include "touchline/metrics/mot_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace touchline {
namespace {

MotObject Obj(std::int64_t id, Box box, double conf = 1, int class_id = -1) {
  return MotObject{id, box, conf, class_id};
}

// One gt object per frame and a prediction on the same box with the given id;
// id -1: no prediction in that frame; id -2: only a far-away prediction (id 99).
MotSequence SingleObject(const std::vector<std::int64_t>& pred_ids) {
  MotSequence s;
  s.name = "single";
  for (size_t t = 0; t < pred_ids.size(); ++t) {
    MotFrame f;
    Box b{10.0 * t, 0, 50, 100};
    f.gt.push_back(Obj(1, b));
    if (pred_ids[t] >= 0) f.pred.push_back(Obj(pred_ids[t], b));
    if (pred_ids[t] == -2) f.pred.push_back(Obj(99, {1000, 1000, 50, 100}));
    s.frames.push_back(f);
  }
  return s;
}

TEST(MotMetrics, NominalPerfectTracking) {
  MotSequence s;
  for (int t = 0; t < 5; ++t) {
    MotFrame f;
    f.gt = {Obj(1, {0, 0, 10, 20}), Obj(2, {100, 0, 10, 20})};
    f.pred = {Obj(7, {100, 0, 10, 20}), Obj(3, {0, 0, 10, 20})};
    s.frames.push_back(f);
  }
  auto m = EvaluateMotSequence(s, {});
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->clear.tp, 10);
  EXPECT_EQ(m->clear.fp, 0);
  EXPECT_EQ(m->clear.fn, 0);
  EXPECT_EQ(m->clear.idsw, 0);
  EXPECT_EQ(m->clear.mt, 2);
  EXPECT_DOUBLE_EQ(m->clear.Mota(), 1.0);
  EXPECT_DOUBLE_EQ(m->clear.Motp(), 1.0);
  EXPECT_DOUBLE_EQ(m->identity.Idf1(), 1.0);
  EXPECT_DOUBLE_EQ(m->hota.MeanHota(), 1.0);
  EXPECT_DOUBLE_EQ(m->hota.MeanLocA(), 1.0);
  EXPECT_EQ(m->gt_ids, 2);
  EXPECT_EQ(m->pred_ids, 2);
}

TEST(MotMetrics, NominalIdentitySwitchHandComputed) {
  // gt 1 over 4 frames; tracker id 10 for frames 1-2, id 11 for frames 3-4.
  auto m = EvaluateMotSequence(SingleObject({10, 10, 11, 11}), {});
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->clear.tp, 4);
  EXPECT_EQ(m->clear.idsw, 1);
  EXPECT_EQ(m->clear.frag, 0);  // Never lost, so one tracked segment.
  EXPECT_DOUBLE_EQ(m->clear.Mota(), 0.75);
  // Best id match 1 <-> 10: IDTP 2, IDFN 2, IDFP 2.
  EXPECT_EQ(m->identity.idtp, 2);
  EXPECT_EQ(m->identity.idfn, 2);
  EXPECT_EQ(m->identity.idfp, 2);
  EXPECT_DOUBLE_EQ(m->identity.Idf1(), 0.5);
  // DetA 1; each pair has A = 2 / (4 + 2 - 2) = 0.5, so AssA = 0.5 and HOTA = sqrt(0.5).
  EXPECT_DOUBLE_EQ(m->hota.MeanDetA(), 1.0);
  EXPECT_DOUBLE_EQ(m->hota.MeanAssA(), 0.5);
  EXPECT_NEAR(m->hota.MeanHota(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(m->hota.MeanAssRe(), 0.5, 1e-12);  // 2/4 per pair.
  EXPECT_NEAR(m->hota.MeanAssPr(), 1.0, 1e-12);  // 2/2 per pair.
}

TEST(MotMetrics, NominalFragmentationAndMostlyTrackedBoundary) {
  // Tracked in 4 of 5 frames with a gap: 2 segments -> Frag 1. The ratio is
  // exactly 0.8, which TrackEval counts as partially tracked (MT needs > 0.8).
  auto m = EvaluateMotSequence(SingleObject({10, 10, -2, 10, 10}), {});
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->clear.tp, 4);
  EXPECT_EQ(m->clear.fn, 1);
  EXPECT_EQ(m->clear.fp, 1);
  EXPECT_EQ(m->clear.frag, 1);
  EXPECT_EQ(m->clear.idsw, 0);
  EXPECT_EQ(m->clear.mt, 0);
  EXPECT_EQ(m->clear.pt, 1);
  EXPECT_EQ(m->clear.ml, 0);
  EXPECT_DOUBLE_EQ(m->clear.Mota(), 0.6);
  EXPECT_DOUBLE_EQ(m->identity.Idr(), 0.8);
  EXPECT_DOUBLE_EQ(m->identity.Idp(), 0.8);
  // TrackEval skips a frame without any tracker box before it updates the
  // "tracked in the previous frame" state, so such a gap is no fragmentation.
  auto quirk = EvaluateMotSequence(SingleObject({10, 10, -1, 10, 10}), {});
  ASSERT_TRUE(quirk);
  EXPECT_EQ(quirk->clear.frag, 0);
  EXPECT_EQ(quirk->clear.fn, 1);
}

TEST(MotMetrics, NominalLocalisationOverAlphas) {
  // IoU ~0.62 in every frame: matched for the 12 alphas 0.05..0.60 only.
  const Box gt{0, 0, 100, 100};
  const Box pred{23.5, 0, 100, 100};
  const double iou = IoU(gt, pred);
  ASSERT_GT(iou, 0.6 + 1e-6);
  ASSERT_LT(iou, 0.65);
  MotSequence s;
  for (int t = 0; t < 3; ++t) {
    MotFrame f;
    f.gt = {Obj(1, gt)};
    f.pred = {Obj(5, pred)};
    s.frames.push_back(f);
  }
  auto m = EvaluateMotSequence(s, {});
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_NEAR(m->clear.Motp(), iou, 1e-12);
  EXPECT_NEAR(m->hota.MeanHota(), 12.0 / 19.0, 1e-12);
  EXPECT_NEAR(m->hota.MeanDetA(), 12.0 / 19.0, 1e-12);
  // TrackEval sets LocA to 1 for alphas with no match (1e-10 / 1e-10).
  EXPECT_NEAR(m->hota.MeanLocA(), (12.0 * iou + 7.0) / 19.0, 1e-12);
}

TEST(MotMetrics, NominalMot17DistractorsAndZeroMarked) {
  MotSequence s;
  MotFrame f;
  f.gt = {Obj(1, {0, 0, 10, 20}, 1, 1),     // pedestrian
          Obj(2, {100, 0, 10, 20}, 0, 7),   // static person (distractor)
          Obj(3, {200, 0, 10, 20}, 0, 1),   // zero-marked pedestrian
          Obj(4, {300, 0, 30, 20}, 0, 3)};  // car, not a distractor
  f.pred = {Obj(1, {0, 0, 10, 20}), Obj(2, {100, 0, 10, 20}), Obj(3, {200, 0, 10, 20}),
            Obj(4, {300, 0, 30, 20})};
  s.frames = {f};
  auto m = EvaluateMotSequence(s, {});  // kAuto -> MOT17 because classes are given.
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->pred_removed, 1);  // Only the box on the static person.
  EXPECT_EQ(m->gt_dets, 1);
  EXPECT_EQ(m->clear.tp, 1);
  EXPECT_EQ(m->clear.fp, 2);  // Boxes on the zero-marked pedestrian and the car stay as FP.
  EXPECT_EQ(m->clear.fn, 0);
  // MOT15 rules: no classes, only zero-marked rows dropped, nothing removed.
  MotEvalOptions mot15;
  mot15.preprocessing = MotPreprocessing::kMot15;
  auto m15 = EvaluateMotSequence(s, mot15);
  ASSERT_TRUE(m15);
  EXPECT_EQ(m15->pred_removed, 0);
  EXPECT_EQ(m15->gt_dets, 1);
  EXPECT_EQ(m15->clear.fp, 3);
}

TEST(MotMetrics, DegenerateEmptyInputs) {
  auto no_pred = EvaluateMotSequence(SingleObject({-1, -1, -1}), {});
  ASSERT_TRUE(no_pred);
  EXPECT_EQ(no_pred->clear.fn, 3);
  EXPECT_EQ(no_pred->clear.ml, 1);
  EXPECT_DOUBLE_EQ(no_pred->clear.Mota(), 0.0);
  EXPECT_DOUBLE_EQ(no_pred->hota.MeanHota(), 0.0);
  EXPECT_EQ(no_pred->identity.idfn, 3);
  MotSequence no_gt;
  MotFrame f;
  f.pred = {Obj(1, {0, 0, 5, 5}), Obj(2, {10, 0, 5, 5})};
  no_gt.frames = {f, MotFrame{}};
  auto m = EvaluateMotSequence(no_gt, {});
  ASSERT_TRUE(m);
  EXPECT_EQ(m->clear.fp, 2);
  EXPECT_EQ(m->identity.idfp, 2);
  EXPECT_DOUBLE_EQ(m->clear.Mota(), -2.0);
  MotSequence nothing;
  auto e = EvaluateMotSequence(nothing, {});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->clear.tp, 0);
}

TEST(MotMetrics, InvalidInput) {
  MotSequence dup;
  dup.name = "seq-a";
  MotFrame f;
  f.gt = {Obj(1, {0, 0, 5, 5})};
  f.pred = {Obj(4, {0, 0, 5, 5}), Obj(4, {10, 0, 5, 5})};
  dup.frames = {MotFrame{}, f};
  auto d = EvaluateMotSequence(dup, {});
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("sequence seq-a frame 2: tracker id 4 appears more than once"),
            std::string::npos)
      << d.error().message;
  MotSequence cls;
  MotFrame g;
  g.gt = {Obj(1, {0, 0, 5, 5})};
  g.pred = {Obj(1, {0, 0, 5, 5}, 1, 3)};
  cls.frames = {g};
  auto c = EvaluateMotSequence(cls, {});
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("only valid for the pedestrian class"), std::string::npos);
  MotSequence bad_gt;
  MotFrame h;
  h.gt = {Obj(1, {0, 0, 5, 5}, 1, 14)};
  h.pred = {Obj(1, {0, 0, 5, 5})};
  bad_gt.frames = {h};
  MotEvalOptions mot17;
  mot17.preprocessing = MotPreprocessing::kMot17;
  auto b = EvaluateMotSequence(bad_gt, mot17);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("class 14"), std::string::npos);
  EXPECT_EQ(MotPreprocessingFromString("mot20"), MotPreprocessing::kMot20);
  EXPECT_FALSE(MotPreprocessingFromString("MOT99").has_value());
}

TEST(MotMetrics, NominalCombineWeightsLikeTrackEval) {
  auto a = EvaluateMotSequence(SingleObject({10, 10, 11, 11}), {});    // AssA 0.5, TP 4
  auto b = EvaluateMotSequence(SingleObject({3, 3, 3, 3, 3, 3}), {});  // AssA 1, TP 6
  ASSERT_TRUE(a && b);
  MotMetrics c = CombineMotMetrics({*a, *b});
  EXPECT_EQ(c.sequences, 2);
  EXPECT_EQ(c.clear.tp, 10);
  EXPECT_EQ(c.clear.idsw, 1);
  EXPECT_DOUBLE_EQ(c.clear.Mota(), 0.9);
  EXPECT_EQ(c.identity.idtp, 8);
  EXPECT_NEAR(c.hota.MeanAssA(), (0.5 * 4 + 1.0 * 6) / 10, 1e-12);
  EXPECT_NEAR(c.hota.MeanHota(), std::sqrt(0.8), 1e-12);
  OrderedJson j = MotMetricsToJson(c);
  EXPECT_NEAR(j["HOTA"].get<double>(), 100 * std::sqrt(0.8), 1e-9);
  EXPECT_EQ(j["IDSW"].get<int>(), 1);
  for (const char* key : {"sequences", "HOTA", "DetA", "AssA", "LocA", "MOTA", "MOTP", "IDF1",
                          "IDP", "IDR", "IDSW", "FP", "FN", "Frag", "MT", "PT", "ML"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

}  // namespace
}  // namespace touchline
