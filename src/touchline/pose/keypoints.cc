#include "touchline/pose/keypoints.h"

namespace touchline {
namespace {

constexpr std::array<std::string_view, kNumCocoKeypoints> kNames = {
    "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};

}  // namespace

std::string_view ToString(CocoKeypoint k) { return kNames[static_cast<size_t>(k)]; }

std::optional<CocoKeypoint> CocoKeypointFromString(std::string_view name) {
  for (int i = 0; i < kNumCocoKeypoints; ++i) {
    if (kNames[static_cast<size_t>(i)] == name) return static_cast<CocoKeypoint>(i);
  }
  return std::nullopt;
}

int FlippedKeypointIndex(int k) {
  // Nose is 0; every later pair is (left, right) = (odd, even).
  if (k <= 0 || k >= kNumCocoKeypoints) return k;
  return (k % 2 == 1) ? k + 1 : k - 1;
}

const std::array<std::pair<int, int>, 19>& CocoSkeleton() {
  // COCO's person skeleton (1-based in the annotation file) made 0-based.
  static const std::array<std::pair<int, int>, 19> kSkeleton = {{{15, 13},
                                                                 {13, 11},
                                                                 {16, 14},
                                                                 {14, 12},
                                                                 {11, 12},
                                                                 {5, 11},
                                                                 {6, 12},
                                                                 {5, 6},
                                                                 {5, 7},
                                                                 {6, 8},
                                                                 {7, 9},
                                                                 {8, 10},
                                                                 {1, 2},
                                                                 {0, 1},
                                                                 {0, 2},
                                                                 {1, 3},
                                                                 {2, 4},
                                                                 {3, 5},
                                                                 {4, 6}}};
  return kSkeleton;
}

}  // namespace touchline
