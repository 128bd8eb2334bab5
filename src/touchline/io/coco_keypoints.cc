#include "touchline/io/coco_keypoints.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

std::string FieldError(std::string_view where, std::string_view key, std::string_view what) {
  return fmt::format("{}: field '{}': {}", where, key, what);
}

// An integer-valued JSON number (Python writes ids as ints, but 3.0 is the
// same id to pycocotools).
Result<std::int64_t> JsonInt(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(const Json* v, JsonField(object, key, where));
  if (v->is_number_unsigned()) {
    if (v->get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX)) {
      return static_cast<std::int64_t>(v->get<std::uint64_t>());
    }
  } else if (v->is_number_integer()) {
    return v->get<std::int64_t>();
  } else if (v->is_number_float()) {
    const double d = v->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15) {
      return static_cast<std::int64_t>(d);
    }
  }
  return ParseError(FieldError(where, key, fmt::format("expected an integer, got {}", v->dump())));
}

Result<double> FiniteNumber(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(double value, JsonNumber(object, key, where));
  if (!std::isfinite(value)) {
    return ParseError(FieldError(where, key, "not a finite number"));
  }
  return value;
}

Result<double> NonNegative(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(double value, FiniteNumber(object, key, where));
  if (value < 0) return ParseError(FieldError(where, key, fmt::format("{} is negative", value)));
  return value;
}

Result<const Json*> JsonArray(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(const Json* v, JsonField(object, key, where));
  if (!v->is_array()) {
    return ParseError(
        FieldError(where, key, fmt::format("expected an array, got {}", v->type_name())));
  }
  return v;
}

// `keypoints`: 51 finite numbers as 17 triples.
Result<KeypointTriples> ReadKeypoints(const Json& object, std::string_view where,
                                      std::string_view third) {
  TL_ASSIGN_OR_RETURN(const Json* v, JsonArray(object, "keypoints", where));
  const size_t expected = 3 * kCocoNumKeypoints;
  if (v->size() != expected) {
    return ParseError(FieldError(
        where, "keypoints",
        fmt::format("expected {} numbers (17 x, y, {}), got {}", expected, third, v->size())));
  }
  KeypointTriples keypoints{};
  for (size_t i = 0; i < expected; ++i) {
    const Json& n = (*v)[i];
    if (!n.is_number() || !std::isfinite(n.get<double>())) {
      return ParseError(
          FieldError(where, "keypoints",
                     fmt::format("element {} (keypoint {} {}) is {}, expected a finite number", i,
                                 kCocoKeypointNames[i / 3],
                                 i % 3 == 0 ? "x" : (i % 3 == 1 ? "y" : third), n.dump())));
    }
    keypoints[i / 3][i % 3] = n.get<double>();
  }
  return keypoints;
}

Result<std::vector<CocoImage>> ReadImages(const Json& root, std::string_view source) {
  TL_ASSIGN_OR_RETURN(const Json* images, JsonArray(root, "images", source));
  std::vector<CocoImage> out;
  std::unordered_set<std::int64_t> ids;
  for (size_t i = 0; i < images->size(); ++i) {
    const Json& e = (*images)[i];
    const std::string where = fmt::format("{}: images[{}]", source, i);
    if (!e.is_object()) return ParseError(where + ": expected a JSON object");
    CocoImage image;
    TL_ASSIGN_OR_RETURN(image.id, JsonInt(e, "id", where));
    if (!ids.insert(image.id).second) {
      return ParseError(fmt::format("{}: duplicate image id {}", where, image.id));
    }
    TL_ASSIGN_OR_RETURN(image.file_name, JsonString(e, "file_name", where));
    TL_ASSIGN_OR_RETURN(std::int64_t width, JsonInt(e, "width", where));
    TL_ASSIGN_OR_RETURN(std::int64_t height, JsonInt(e, "height", where));
    if (width <= 0 || height <= 0 || width > INT32_MAX || height > INT32_MAX) {
      return ParseError(
          fmt::format("{}: image size {} x {} (must be positive)", where, width, height));
    }
    image.width_px = static_cast<int>(width);
    image.height_px = static_cast<int>(height);
    out.push_back(std::move(image));
  }
  return out;
}

// Finds the person category and checks its keypoint names.
Status ReadPersonCategory(const Json& root, std::string_view source, CocoKeypointDataset* dataset) {
  TL_ASSIGN_OR_RETURN(const Json* categories, JsonArray(root, "categories", source));
  for (size_t i = 0; i < categories->size(); ++i) {
    const Json& c = (*categories)[i];
    const std::string where = fmt::format("{}: categories[{}]", source, i);
    if (!c.is_object()) return ParseError(where + ": expected a JSON object");
    TL_ASSIGN_OR_RETURN(std::string name, JsonString(c, "name", where));
    if (name != "person") continue;
    TL_ASSIGN_OR_RETURN(dataset->person_category_id, JsonInt(c, "id", where));
    TL_ASSIGN_OR_RETURN(const Json* names, JsonArray(c, "keypoints", where + " (person)"));
    if (names->size() != kCocoNumKeypoints) {
      return ParseError(
          fmt::format("{} (person): field 'keypoints': {} names, expected the 17 COCO "
                      "keypoints",
                      where, names->size()));
    }
    for (int k = 0; k < kCocoNumKeypoints; ++k) {
      const Json& n = (*names)[k];
      if (!n.is_string() || n.get<std::string>() != kCocoKeypointNames[k]) {
        return ParseError(
            fmt::format("{} (person): keypoints[{}] is {}, expected \"{}\" (COCO-17 order)", where,
                        k, n.dump(), kCocoKeypointNames[k]));
      }
    }
    if (const auto it = c.find("skeleton"); it != c.end()) {
      const std::string swhere = where + " (person): field 'skeleton'";
      if (!it->is_array()) return ParseError(swhere + ": expected an array of pairs");
      for (size_t j = 0; j < it->size(); ++j) {
        const Json& pair = (*it)[j];
        const auto in_range = [](const Json& v) {
          return v.is_number_integer() && v.get<std::int64_t>() >= 1 &&
                 v.get<std::int64_t>() <= kCocoNumKeypoints;
        };
        if (!pair.is_array() || pair.size() != 2 || !in_range(pair[0]) || !in_range(pair[1])) {
          return ParseError(
              fmt::format("{}: element {} is {}, expected [a, b] with 1 <= a, b <= 17", swhere, j,
                          pair.dump()));
        }
        dataset->skeleton.push_back({pair[0].get<int>(), pair[1].get<int>()});
      }
    }
    return OkStatus();
  }
  return ParseError(std::string(source) + ": categories: no category named \"person\"");
}

Result<KeypointGroundTruth> ReadAnnotation(const Json& e, const std::string& base,
                                           std::int64_t person_id) {
  if (!e.is_object()) return ParseError(base + ": expected a JSON object");
  KeypointGroundTruth g;
  TL_ASSIGN_OR_RETURN(g.id, JsonInt(e, "id", base));
  const std::string where = fmt::format("{} (id {})", base, g.id);
  TL_ASSIGN_OR_RETURN(g.image_id, JsonInt(e, "image_id", where));
  TL_ASSIGN_OR_RETURN(std::int64_t category, JsonInt(e, "category_id", where));
  if (category != person_id) {
    return ParseError(
        FieldError(where, "category_id",
                   fmt::format("{} is not the person category ({})", category, person_id)));
  }
  TL_ASSIGN_OR_RETURN(const Json* bbox, JsonArray(e, "bbox", where));
  if (bbox->size() != 4 || !std::all_of(bbox->begin(), bbox->end(), [](const Json& v) {
        return v.is_number() && std::isfinite(v.get<double>());
      })) {
    return ParseError(
        FieldError(where, "bbox",
                   fmt::format("expected 4 finite numbers [x, y, w, h], got {}", bbox->dump())));
  }
  g.box = {(*bbox)[0].get<double>(), (*bbox)[1].get<double>(), (*bbox)[2].get<double>(),
           (*bbox)[3].get<double>()};
  if (g.box.w_px < 0 || g.box.h_px < 0) {
    return ParseError(FieldError(where, "bbox", fmt::format("negative size in {}", bbox->dump())));
  }
  TL_ASSIGN_OR_RETURN(g.area, NonNegative(e, "area", where));
  TL_ASSIGN_OR_RETURN(const Json* crowd, JsonField(e, "iscrowd", where));
  if (crowd->is_boolean()) {
    g.iscrowd = crowd->get<bool>();
  } else if (crowd->is_number_integer() && (*crowd == 0 || *crowd == 1)) {
    g.iscrowd = *crowd == 1;
  } else {
    return ParseError(
        FieldError(where, "iscrowd", fmt::format("expected 0 or 1, got {}", crowd->dump())));
  }
  TL_ASSIGN_OR_RETURN(g.keypoints, ReadKeypoints(e, where, "v"));
  int labelled = 0;
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    const double v = g.keypoints[k][2];
    if (v != 0 && v != 1 && v != 2) {
      return ParseError(FieldError(where, "keypoints",
                                   fmt::format("keypoint {} ({}): v = {} (must be 0, 1 or 2)", k,
                                               kCocoKeypointNames[k], v)));
    }
    labelled += v > 0;
  }
  TL_ASSIGN_OR_RETURN(std::int64_t num_keypoints, JsonInt(e, "num_keypoints", where));
  if (num_keypoints != labelled) {
    return ParseError(
        FieldError(where, "num_keypoints",
                   fmt::format("{}, but {} keypoints have v > 0", num_keypoints, labelled)));
  }
  g.num_keypoints = labelled;
  return g;
}

}  // namespace

Result<CocoKeypointDataset> ParseCocoKeypoints(std::string_view text, std::string_view source) {
  TL_ASSIGN_OR_RETURN(Json root, ParseJson(text, source));
  if (!root.is_object()) return ParseError(std::string(source) + ": expected a JSON object");
  CocoKeypointDataset dataset;
  TL_ASSIGN_OR_RETURN(dataset.images, ReadImages(root, source));
  TL_RETURN_IF_ERROR(ReadPersonCategory(root, source, &dataset));
  std::unordered_set<std::int64_t> image_ids;
  for (const CocoImage& image : dataset.images) image_ids.insert(image.id);

  TL_ASSIGN_OR_RETURN(const Json* annotations, JsonArray(root, "annotations", source));
  std::unordered_set<std::int64_t> ids;
  for (size_t i = 0; i < annotations->size(); ++i) {
    const std::string base = fmt::format("{}: annotations[{}]", source, i);
    TL_ASSIGN_OR_RETURN(KeypointGroundTruth g,
                        ReadAnnotation((*annotations)[i], base, dataset.person_category_id));
    const std::string where = fmt::format("{} (id {})", base, g.id);
    if (!ids.insert(g.id).second) return ParseError(where + ": duplicate annotation id");
    if (!image_ids.contains(g.image_id)) {
      return ParseError(
          FieldError(where, "image_id", fmt::format("{} is not in 'images'", g.image_id)));
    }
    dataset.annotations.push_back(g);
  }
  return dataset;
}

Result<CocoKeypointDataset> ReadCocoKeypoints(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseCocoKeypoints(text, path.string());
}

Result<std::vector<KeypointPrediction>> ParseCocoKeypointResults(std::string_view text,
                                                                 std::string_view source,
                                                                 std::int64_t category_id) {
  TL_ASSIGN_OR_RETURN(Json root, ParseJson(text, source));
  if (!root.is_array()) {
    return ParseError(std::string(source) + ": expected a JSON array of results");
  }
  std::vector<KeypointPrediction> out;
  out.reserve(root.size());
  for (size_t i = 0; i < root.size(); ++i) {
    const Json& e = root[i];
    const std::string where = fmt::format("{}: [{}]", source, i);
    if (!e.is_object()) return ParseError(where + ": expected a JSON object");
    KeypointPrediction p;
    TL_ASSIGN_OR_RETURN(p.image_id, JsonInt(e, "image_id", where));
    TL_ASSIGN_OR_RETURN(std::int64_t category, JsonInt(e, "category_id", where));
    if (category != category_id) {
      return ParseError(
          FieldError(where, "category_id", fmt::format("{}, expected {}", category, category_id)));
    }
    TL_ASSIGN_OR_RETURN(p.keypoints, ReadKeypoints(e, where, "score"));
    TL_ASSIGN_OR_RETURN(p.score, FiniteNumber(e, "score", where));
    out.push_back(p);
  }
  return out;
}

Result<std::vector<KeypointPrediction>> ReadCocoKeypointResults(const std::filesystem::path& path,
                                                                std::int64_t category_id) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseCocoKeypointResults(text, path.string(), category_id);
}

Result<std::string> FormatCocoKeypointResults(const std::vector<KeypointPrediction>& predictions,
                                              std::int64_t category_id) {
  OrderedJson list = OrderedJson::array();
  for (size_t i = 0; i < predictions.size(); ++i) {
    const KeypointPrediction& p = predictions[i];
    OrderedJson keypoints = OrderedJson::array();
    for (const auto& k : p.keypoints) {
      for (double v : k) {
        if (!std::isfinite(v)) {
          return InvalidArgument(
              fmt::format("prediction #{} (image {}): non-finite keypoint value", i, p.image_id));
        }
        keypoints.push_back(v);
      }
    }
    if (!std::isfinite(p.score)) {
      return InvalidArgument(
          fmt::format("prediction #{} (image {}): score {} is not finite", i, p.image_id, p.score));
    }
    OrderedJson entry;
    entry["image_id"] = p.image_id;
    entry["category_id"] = category_id;
    entry["keypoints"] = std::move(keypoints);
    entry["score"] = p.score;
    list.push_back(std::move(entry));
  }
  return list.dump() + "\n";
}

Status WriteCocoKeypointResults(const std::filesystem::path& path,
                                const std::vector<KeypointPrediction>& predictions,
                                std::int64_t category_id) {
  auto text = FormatCocoKeypointResults(predictions, category_id);
  if (!text) return std::unexpected(text.error().WithContext(path.string()));
  return WriteFileAtomic(path, *text);
}

Status CheckPredictionImages(const CocoKeypointDataset& dataset,
                             const std::vector<KeypointPrediction>& predictions) {
  std::unordered_set<std::int64_t> ids;
  for (const CocoImage& image : dataset.images) ids.insert(image.id);
  for (size_t i = 0; i < predictions.size(); ++i) {
    if (!ids.contains(predictions[i].image_id)) {
      return InvalidArgument(fmt::format(
          "prediction #{}: image {} is not in the ground truth's images (pycocotools' loadRes "
          "refuses such results)",
          i, predictions[i].image_id));
    }
  }
  return OkStatus();
}

}  // namespace touchline
