// Human pose as the 17 COCO keypoints (Lin et al. 2014, "Microsoft COCO:
// Common Objects in Context", keypoint task): the value type every pose
// stage passes on, the left/right permutation used by flip augmentation and
// flip testing, and the skeleton drawn on frames.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "touchline/math/box.h"
#include "touchline/util/ids.h"

namespace touchline {

// COCO-17 keypoint order (the order of the COCO annotations, of pose.csv and
// of every model Touchline reads).
enum class CocoKeypoint : int {
  kNose = 0,
  kLeftEye,
  kRightEye,
  kLeftEar,
  kRightEar,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
};
inline constexpr int kNumCocoKeypoints = 17;

// "nose", "left_eye", ... as in the COCO categories and pose.csv columns.
std::string_view ToString(CocoKeypoint k);
std::optional<CocoKeypoint> CocoKeypointFromString(std::string_view name);

// Index of the same joint on the other side (left_eye <-> right_eye, nose
// stays): what a horizontal flip of the image does to the labels.
int FlippedKeypointIndex(int k);

// Limb segments (pairs of keypoint indices) for drawing, as in the COCO
// person category's skeleton, 0-based.
const std::array<std::pair<int, int>, 19>& CocoSkeleton();

// One keypoint in image pixels of the original frame (doc/concepts.md).
struct Keypoint {
  double x_px = 0;
  double y_px = 0;
  // Model confidence 0..1 (the heatmap peak); 0 = not found.
  double score = 0;
};

// The pose of one person in one frame.
struct PoseKeypoints {
  frame_index_t frame = kInvalidFrameIndex;
  time_ms_t time_ms = 0;
  track_id_t track_id = kInvalidTrackId;  // kInvalidTrackId for stills.
  Box box;                                // The person box the crop came from.
  std::array<Keypoint, kNumCocoKeypoints> keypoints{};
  // Mean score of the keypoints above the estimator's visibility threshold
  // (0 when none): the pose's own confidence.
  double score = 0;
  // False when the person is too small in the image for trustworthy
  // keypoints (box height below PoseOptions::reliable_min_height_px; the
  // chapter's ~100 px): the keypoints are kept but derived figures are
  // flagged, never presented as measured.
  bool reliable = false;

  const Keypoint& operator[](CocoKeypoint k) const { return keypoints[static_cast<size_t>(k)]; }
  Keypoint& operator[](CocoKeypoint k) { return keypoints[static_cast<size_t>(k)]; }
};

}  // namespace touchline
