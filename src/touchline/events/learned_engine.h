// The standalone learned event engine: the chapter's sliding-window
// classification (section 23.6, y_t = f(X_{t-w:t+w})). Every frame with a
// ball gets a feature vector from the tracking around it (ball speed,
// acceleration and turn before and after, distances from the ball to the
// nearest player and to the nearest players of each team, who controlled
// the ball before and who controls it next, position on the pitch towards
// the attacked goal, the defending team's back line, when the ball was last
// and will next be out of view and where). Two random forests (OpenCV ml
// RTrees, Breiman 2001; doc/events.md says why) give per frame the
// probability of each event type starting there: the *kick* head (pass,
// shot, ball out: the ball leaving a player) and the *control* head
// (carry = a reception, goal, throw-in, corner, goal kick, kick-off). Rare
// classes are weighted by inverse frequency (class priors). Peak picking
// with non-maximum suppression in time turns the probabilities into
// moments; post-processing reads players, team, receiver, outcome and the
// possession changes (interception, ball lost, recovery) from the order of
// the moments, and the peak probability is the confidence.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "touchline/events/event.h"
#include "touchline/events/tracking_data.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline::events {

// The two heads and their classes (0 is "no event starts here").
enum class LearnedHead { kKick = 0, kControl = 1 };
inline constexpr int kNumLearnedHeads = 2;
// Event types of each head's classes 1..n, in class order.
const std::vector<EventType>& LearnedClasses(LearnedHead head);

// Names of the per-frame features, in the order of FrameFeatures' rows.
const std::vector<std::string>& FrameFeatureNames();

struct FrameFeatures {
  std::vector<size_t> frames;            // Frame indices (frames with a ball and players).
  std::vector<std::vector<float>> rows;  // One row per entry of `frames`.
};
// `data` needs speeds and attack directions (the readers fill both).
FrameFeatures ComputeFrameFeatures(const TrackingData& data);

// Class of every feature row per head, from reference events: a frame within
// `label_radius` frames of an event's start gets that event's class (the
// rarer class wins where two meet). Events of types no head learns
// (interception, recovery, ball lost, challenge, free kick) are ignored.
std::vector<std::vector<int>> FrameLabels(const TrackingData& data, const FrameFeatures& features,
                                          const std::vector<Event>& events, int label_radius = 1);

struct LearnedTrainingOptions {
  int trees = 60;
  int max_depth = 12;
  int min_samples = 5;
  // Keep one "no event" row in this many (the rest are near-duplicates of
  // their neighbours); every event row is kept. Deterministic (seed).
  int negative_stride = 4;
  std::uint64_t seed = 1;
  Status Validate() const;
};

struct LearnedTrainingSummary {
  int rows = 0;
  std::vector<std::vector<int>> class_counts;  // Per head, rows per class.
  std::vector<std::vector<double>> priors;     // Per head, class weights.
};

struct LearnedDecodeOptions {
  // Per head, per class (index 0 unused): a peak needs at least this probability.
  std::vector<std::vector<double>> thresholds;
  // Peaks of one head closer than this are one event (the larger wins).
  double nms_s = 0.5;
  Status Validate() const;
};

class LearnedEventModel {
 public:
  static Result<std::unique_ptr<LearnedEventModel>> Train(
      const std::vector<FrameFeatures>& features,
      const std::vector<std::vector<std::vector<int>>>& labels,  // [match][head][row]
      const LearnedTrainingOptions& options, LearnedTrainingSummary* summary);
  // Loads MODEL (OpenCV YAML with both forests and the decoding thresholds)
  // and checks its card's feature list when MODEL.card.json exists.
  static Result<std::unique_ptr<LearnedEventModel>> Load(const std::filesystem::path& path);
  // Writes MODEL and MODEL.card.json (`card` merged in).
  Status Save(const std::filesystem::path& path, const OrderedJson& card) const;

  // Per head, per row, per class: the share of trees voting for the class.
  std::vector<std::vector<std::vector<float>>> Probabilities(const FrameFeatures& f) const;

  const LearnedDecodeOptions& decode() const { return decode_; }
  void set_decode(LearnedDecodeOptions d) { decode_ = std::move(d); }
  ~LearnedEventModel();

 private:
  struct Impl;
  explicit LearnedEventModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  LearnedDecodeOptions decode_;
};

// Default decoding: threshold 0.5 for every class, NMS 0.5 s.
LearnedDecodeOptions DefaultLearnedDecode();

// Events from per-frame probabilities (Probabilities()) by peak picking and
// post-processing; source kLearned, confidence the peak probability.
Result<std::vector<Event>> DecodeLearnedEvents(
    const TrackingData& data, const FrameFeatures& features,
    const std::vector<std::vector<std::vector<float>>>& probabilities,
    const LearnedDecodeOptions& options);

// Features, probabilities and decoding in one call, with the model's own
// decoding options.
Result<std::vector<Event>> DetectEventsLearned(const TrackingData& data,
                                               const LearnedEventModel& model);

}  // namespace touchline::events
