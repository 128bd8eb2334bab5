#include "touchline/pipeline/online_pass.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "touchline/detect/detections_file.h"
#include "touchline/pipeline/ball_stage.h"
#include "touchline/pipeline/calibrate_stage.h"
#include "touchline/pipeline/carry_stage.h"
#include "touchline/pipeline/team_stage.h"
#include "touchline/pipeline/track_stage.h"
#include "touchline/pipeline/write_stage.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/video/video_writer.h"

namespace touchline {
namespace {

constexpr int kFrames = 30;

// Three textured "players" walking 2-3 px a frame over grass, and their
// boxes as detections.
void WriteClip(const std::filesystem::path& dir) {
  cv::RNG rng(3);
  std::vector<cv::Mat> patches;
  for (int i = 0; i < 3; ++i) {
    cv::Mat p(36, 14, CV_8UC3);
    rng.fill(p, cv::RNG::UNIFORM, 0, 255);
    patches.push_back(p);
  }
  VideoWriterOptions vo;
  vo.fps = 25;
  auto writer = VideoWriter::Open(dir / "clip.mp4", {320, 240}, vo);
  ASSERT_TRUE(writer);
  std::vector<FrameDetections> all;
  for (int f = 0; f < kFrames; ++f) {
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar(50, 150, 60));
    FrameDetections fd;
    fd.frame = f;
    fd.time_ms = f * 40.0;
    fd.width_px = 320;
    fd.height_px = 240;
    for (int i = 0; i < 3; ++i) {
      const cv::Point at(30 + 80 * i + 2 * f, 60 + 40 * i + (i == 1 ? f : 0));
      patches[static_cast<size_t>(i)].copyTo(
          image(cv::Rect(at, patches[static_cast<size_t>(i)].size())));
      fd.detections.push_back({Box{double(at.x), double(at.y), 14, 36}, 0.9f, Role::kPerson, 0});
    }
    ASSERT_TRUE(writer->Write(image));
    all.push_back(fd);
  }
  ASSERT_TRUE(writer->Close());
  ASSERT_TRUE(WriteDetectionsFile(dir / "detections.jsonl", all));
}

// A stage that sleeps, stops the run or fails at a frame, and records what
// it saw.
class ProbeStage : public Stage {
 public:
  std::string_view Name() const override { return "probe"; }
  Status Process(FrameWork& work) override {
    seen.push_back(work.frame.index);
    if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    if (stop && work.frame.index == stop_at) stop->store(15);
    if (work.frame.index == fail_at)
      return InvalidArgument("probe: failing at frame " + std::to_string(fail_at));
    return OkStatus();
  }
  std::vector<frame_index_t> seen;
  int sleep_ms = 0;
  StopFlag* stop = nullptr;
  long long stop_at = -1, fail_at = -1;
};

struct Chain {
  std::unique_ptr<DecodeStage> decode;
  std::unique_ptr<CutStage> cut;
  std::unique_ptr<FramePolicy> policy;
  std::unique_ptr<DetectStage> detect;
  std::unique_ptr<CarryStage> carry;
  std::unique_ptr<CalibrateStage> calibrate;
  std::unique_ptr<TrackStage> track;
  std::unique_ptr<TeamStage> team;
  std::unique_ptr<BallStage> ball;
  std::unique_ptr<WriteStage> write;
  ProbeStage probe;
  OnlineStages stages;
};

std::unique_ptr<Chain> MakeChain(const std::filesystem::path& clip_dir,
                                 const std::filesystem::path& out, bool live = false) {
  auto c = std::make_unique<Chain>();
  DecodeStageOptions d;
  d.video = (clip_dir / "clip.mp4").string();
  d.live = live;
  auto decode = DecodeStage::Open(d);
  EXPECT_TRUE(decode) << decode.error().ToString();
  c->decode = std::move(*decode);
  c->cut = std::make_unique<CutStage>(CutStageOptions{});
  FramePolicyOptions p;
  p.auto_calibration = false;  // No pitch in this clip.
  c->policy = std::make_unique<FramePolicy>(p);
  DetectStageOptions det;
  det.detections_file = (clip_dir / "detections.jsonl").string();
  c->detect = std::move(*DetectStage::Create(det));
  c->carry = std::make_unique<CarryStage>(CarryStageOptions{});
  c->calibrate =
      std::make_unique<CalibrateStage>(DefaultPitchModel(), std::nullopt, CalibrateStageOptions{});
  c->track = std::move(*TrackStage::Create(TrackStageOptions{}));
  c->team = std::make_unique<TeamStage>(TeamStageOptions{});
  c->ball = std::make_unique<BallStage>(MakeGreedyBallTracker({}));
  WriteStageOptions w;
  w.dir = out;
  EXPECT_TRUE(EnsureDirectory(out));
  c->write = std::move(*WriteStage::Open(w));
  c->stages.decode = c->decode.get();
  c->stages.cut = c->cut.get();
  c->stages.policy = c->policy.get();
  c->stages.detect = c->detect.get();
  c->stages.stages = {c->carry.get(), c->calibrate.get(), c->track.get(), c->team.get(),
                      c->ball.get(),  c->write.get(),     &c->probe};
  return c;
}

TEST(OnlinePass, ThreadsGiveTheSameRowsAsOneThread) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  std::string rows[2];
  for (int threads = 0; threads < 2; ++threads) {
    const auto out = dir / (threads ? "threads" : "one");
    auto chain = MakeChain(dir, out);
    OnlinePassOptions o;
    o.threads = threads == 1;
    RunOutcome outcome;
    OnlinePassReport report;
    ASSERT_TRUE(RunOnlinePass(chain->stages, o, nullptr, &outcome, &report));
    ASSERT_TRUE(chain->write->Close());
    EXPECT_EQ(report.frames, kFrames);
    EXPECT_EQ(report.dropped_frames, 0);
    EXPECT_EQ(outcome.status, RunStatus::kComplete);
    EXPECT_EQ(chain->detect->runs(), 12);  // 10 Hz over 1.2 s: frames 0, 3, 5, 8, ..., 28.
    EXPECT_GT(chain->carry->carried_boxes(), 3 * 15);
    for (const char* stage : {"decode", "shot_cut", "detect", "carry", "track", "write"}) {
      EXPECT_TRUE(report.stage_ms.count(stage)) << stage;
    }
    auto text = ReadFileToString(out / "tracks_pass1.csv");
    ASSERT_TRUE(text);
    rows[threads] = *text;
  }
  EXPECT_EQ(rows[0], rows[1]);
  // Three players followed on (nearly) every frame: detected or carried.
  const auto parsed = ParseTrackingCsv(rows[1]);
  ASSERT_TRUE(parsed);
  EXPECT_GE(parsed->size(), 3u * (kFrames - 4));
}

TEST(OnlinePass, StopAndErrorEndTheRunWithWhatGotThrough) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  for (bool threads : {false, true}) {
    StopFlag stop{0};
    auto chain = MakeChain(dir, dir / (threads ? "stop_t" : "stop_1"));
    chain->probe.stop = &stop;
    chain->probe.stop_at = 5;
    OnlinePassOptions o;
    o.threads = threads;
    RunOutcome outcome;
    OnlinePassReport report;
    ASSERT_TRUE(RunOnlinePass(chain->stages, o, &stop, &outcome, &report));
    EXPECT_EQ(report.frames, 6);  // Frame 5 finished, then the stop was read.
    EXPECT_EQ(outcome.status, RunStatus::kInterrupted);
    EXPECT_EQ(outcome.frame, 6);

    auto failing = MakeChain(dir, dir / (threads ? "fail_t" : "fail_1"));
    failing->probe.fail_at = 3;
    RunOutcome failed_outcome;
    OnlinePassReport failed;
    const Status s = RunOnlinePass(failing->stages, o, nullptr, &failed_outcome, &failed);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("failing at frame 3"), std::string::npos);
    EXPECT_EQ(failed.frames, 3);
  }
}

// A live source feeding a pipeline that needs 100 ms a frame (the clip runs
// at 40 ms a frame): frames are dropped instead of queued, each one seen is
// at most one frame behind, and every frame is either processed or counted
// as dropped.
TEST(OnlinePass, LiveSourceDropsFramesWhenBehindAndCountsThem) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  auto chain = MakeChain(dir, dir / "live", /*live=*/true);
  chain->probe.sleep_ms = 100;
  OnlinePassReport report;
  RunOutcome outcome;
  ASSERT_TRUE(RunOnlinePass(chain->stages, OnlinePassOptions{}, nullptr, &outcome, &report));
  EXPECT_GT(report.dropped_frames, 0);
  EXPECT_EQ(report.frames + report.dropped_frames, kFrames);
  EXPECT_EQ(report.frames, static_cast<long long>(chain->probe.seen.size()));
  for (size_t i = 1; i < chain->probe.seen.size(); ++i)
    EXPECT_GT(chain->probe.seen[i], chain->probe.seen[i - 1]);
  EXPECT_EQ(report.latency.count(), report.frames);
  // Latency counts from the frame's arrival on the feed: at least the
  // 100 ms of work.
  EXPECT_GE(*report.latency.Percentile(0.5), 100.0);
}

TEST(OnlinePass, InvalidOptionsNameTheField) {
  OnlinePassOptions o;
  o.queue_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("queue_frames"), std::string::npos);
  LatencyHistogram h;
  EXPECT_EQ(h.Percentile(0.5), std::nullopt);
  for (int i = 1; i <= 100; ++i) h.Add(i);
  EXPECT_NEAR(*h.Percentile(0.99), 99.0, 0.5);
}

}  // namespace
}  // namespace touchline
