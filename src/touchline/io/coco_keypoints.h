// COCO person keypoint files (Lin et al. 2014, "Microsoft COCO"; format at
// cocodataset.org/#format-data and #format-results): the ground-truth
// person_keypoints_*.json (images, annotations with 17 x (x, y, v) keypoints,
// the person category and its keypoint names) and the keypoint results list
// ([{image_id, category_id, keypoints, score}]) that pycocotools' loadRes and
// COCOeval(iouType='keypoints') read. Values map onto the metrics module's
// KeypointGroundTruth / KeypointPrediction (pose/coco_keypoint_data.h), which
// metrics/keypoint_ap.h scores. Field
// details are in doc/formats.md.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/pose/coco_keypoint_data.h"
#include "touchline/util/status.h"

namespace touchline {

// One `images` entry.
struct CocoImage {
  std::int64_t id = 0;
  std::string file_name;
  int width_px = 0;
  int height_px = 0;
};

struct CocoKeypointDataset {
  std::vector<CocoImage> images;  // File order.
  // The person annotations, file order. Crowd regions (iscrowd 1, usually with
  // an RLE `segmentation`, which is not read) and people without keypoints
  // are kept: the evaluation ignores them, as COCOeval does.
  std::vector<KeypointGroundTruth> annotations;
  std::int64_t person_category_id = 1;
  // The person category's `skeleton`: pairs of 1-based keypoint indices
  // (empty when the file has none).
  std::vector<std::array<int, 2>> skeleton;
};

// Parses a COCO keypoint ground-truth file. Required: `images` (id, file_name,
// width, height), `annotations` (id, image_id, category_id, bbox [x, y, w, h],
// area, iscrowd, keypoints: 51 numbers, num_keypoints), `categories` with a
// category named "person" whose `keypoints` are the 17 COCO names in COCO
// order. Errors (kParse) name the source and the entry, e.g.
// "gt.json: annotations[4] (id 17): field 'keypoints': expected 51 numbers
// (17 x, y, v), got 50": malformed JSON, missing fields, wrong types,
// non-integer ids, v outside {0, 1, 2}, num_keypoints not the count of v > 0,
// negative or non-finite sizes, duplicate image or annotation ids, an
// annotation of an unknown image or of a category other than person.
Result<CocoKeypointDataset> ParseCocoKeypoints(std::string_view text,
                                               std::string_view source = "<string>");
Result<CocoKeypointDataset> ReadCocoKeypoints(const std::filesystem::path& path);

// Parses a COCO keypoint results list: a JSON array of {image_id,
// category_id, keypoints (51 numbers: x, y, confidence), score}. Entries must
// have category_id == category_id. Errors name the source and entry index.
Result<std::vector<KeypointPrediction>> ParseCocoKeypointResults(
    std::string_view text, std::string_view source = "<string>", std::int64_t category_id = 1);
Result<std::vector<KeypointPrediction>> ReadCocoKeypointResults(const std::filesystem::path& path,
                                                                std::int64_t category_id = 1);

// The results list as pycocotools reads it (keypoints as x, y, confidence
// triples flattened to 51 numbers), in input order, numbers in shortest
// round-trip form. Non-finite values are an error (JSON has none).
Result<std::string> FormatCocoKeypointResults(const std::vector<KeypointPrediction>& predictions,
                                              std::int64_t category_id = 1);
Status WriteCocoKeypointResults(const std::filesystem::path& path,
                                const std::vector<KeypointPrediction>& predictions,
                                std::int64_t category_id = 1);

// pycocotools' loadRes refuses results on images that the ground truth does
// not list; this is the same check, naming the first such prediction.
Status CheckPredictionImages(const CocoKeypointDataset& dataset,
                             const std::vector<KeypointPrediction>& predictions);

}  // namespace touchline
