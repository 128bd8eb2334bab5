#include "touchline/detect/yolo_decode.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace touchline {
namespace {

long long GridCells(cv::Size input, const std::vector<int>& strides) {
  long long total = 0;
  for (int s : strides) {
    total += static_cast<long long>(input.width / s) * (input.height / s);
  }
  return total;
}

std::string ShapeString(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) {
    if (i) s.push_back(',');
    s.append(std::to_string(m.size[i]));
  }
  s.push_back(']');
  return s;
}

// Rows x cols view of an output: [1, A, B] or [A, B].
bool RowsCols(const cv::Mat& m, int* rows, int* cols) {
  if (m.dims == 3 && m.size[0] == 1) {
    *rows = m.size[1];
    *cols = m.size[2];
    return true;
  }
  if (m.dims == 2) {
    *rows = m.size[0];
    *cols = m.size[1];
    return true;
  }
  return false;
}

struct BestClass {
  int index = -1;
  float score = 0;
};

// Best class among those with a role; `at(k)` returns class k's probability.
template <typename At>
BestClass PickClass(int num_classes, const std::vector<Role>& roles, At at) {
  BestClass best;
  for (int k = 0; k < num_classes; ++k) {
    if (roles[k] == Role::kUnknown) continue;
    const float p = at(k);
    if (best.index < 0 || p > best.score) best = {k, p};
  }
  return best;
}

void Push(std::vector<Detection>& out, const DecodeParams& params, BestClass best, float score,
          double cx, double cy, double w, double h) {
  if (best.index < 0 || !(score >= params.class_min_score[best.index])) return;
  if (!(w > 0 && h > 0) || !std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(w) ||
      !std::isfinite(h)) {
    return;
  }
  Detection d;
  d.box = Box::FromCenter(cx, cy, w, h);
  d.score = score;
  d.class_id = best.index;
  d.role = params.class_roles[best.index];
  out.push_back(d);
}

}  // namespace

Result<LayoutGuess> DetectLayout(const std::vector<cv::Mat>& outputs, cv::Size input_size_px,
                                 const std::vector<int>& strides, ModelLayout card_layout,
                                 bool darknet) {
  if (outputs.empty()) return Unsupported("model produced no outputs");
  std::string shapes;
  for (const auto& o : outputs) {
    if (!shapes.empty()) shapes.push_back(' ');
    shapes.append(ShapeString(o));
  }
  if (darknet || card_layout == ModelLayout::kDarknet) {
    int cols = -1;
    for (const auto& o : outputs) {
      int r = 0, c = 0;
      if (!RowsCols(o, &r, &c) || c < 6 || (cols >= 0 && c != cols)) {
        return Unsupported(fmt::format(
            "output shapes {} match no known layout (Darknet YOLO layers give [N, 5+C])", shapes));
      }
      cols = c;
    }
    return LayoutGuess{ModelLayout::kDarknet, cols - 5};
  }
  if (outputs.size() != 1) {
    return Unsupported(fmt::format(
        "output shapes {} match no known layout (expected one [1,N,5+C] or [1,4+C,N] tensor)",
        shapes));
  }
  int a = 0, b = 0;
  if (!RowsCols(outputs[0], &a, &b)) {
    return Unsupported(fmt::format("output shape {} matches no known layout", shapes));
  }
  const long long cells = GridCells(input_size_px, strides);
  const bool yolox_shape = a == cells && b >= 6;
  const bool v5_shape = a == 3 * cells && b >= 6;
  const bool v8_shape = b == cells && a >= 5;
  auto no_match = [&](std::string_view wanted) {
    return Unsupported(fmt::format(
        "output shape {} does not match layout {} at input {}x{} ({} grid cells over strides)",
        shapes, wanted, input_size_px.width, input_size_px.height, cells));
  };
  switch (card_layout) {
    case ModelLayout::kYolox:
      if (!yolox_shape) return no_match("yolox ([1,cells,5+C])");
      return LayoutGuess{ModelLayout::kYolox, b - 5};
    case ModelLayout::kYoloV5:
      // Decoded exports come with any row count: accept any [1, N, 5+C].
      if (b < 6) return no_match("yolov5 ([1,N,5+C])");
      return LayoutGuess{ModelLayout::kYoloV5, b - 5};
    case ModelLayout::kYoloV8:
      if (a < 5) return no_match("yolov8 ([1,4+C,N])");
      return LayoutGuess{ModelLayout::kYoloV8, a - 4};
    case ModelLayout::kAuto:
    case ModelLayout::kDarknet:
      break;
  }
  if (yolox_shape) return LayoutGuess{ModelLayout::kYolox, b - 5};
  if (v5_shape) return LayoutGuess{ModelLayout::kYoloV5, b - 5};
  if (v8_shape) return LayoutGuess{ModelLayout::kYoloV8, a - 4};
  return Unsupported(fmt::format(
      "output shape {} matches no known layout at input {}x{}: expected [1,{},5+C] (YOLOX), "
      "[1,{},5+C] (YOLOv5) or [1,4+C,{}] (YOLOv8/11); give a model card with 'layout' if the "
      "export is unusual",
      shapes, input_size_px.width, input_size_px.height, cells, 3 * cells, cells));
}

Result<std::vector<Detection>> DecodeYoloOutputs(const std::vector<cv::Mat>& outputs,
                                                 const DecodeParams& params) {
  const int num_classes = static_cast<int>(params.class_roles.size());
  if (params.class_min_score.size() != params.class_roles.size()) {
    return InvalidArgument("DecodeParams: class_min_score and class_roles differ in length");
  }
  std::vector<Detection> out;
  for (const cv::Mat& raw : outputs) {
    if (raw.type() != CV_32F) return Unsupported("model output is not float32");
    const cv::Mat m = raw.isContinuous() ? raw : raw.clone();
    int a = 0, b = 0;
    if (!RowsCols(m, &a, &b)) {
      return Unsupported(fmt::format("output shape {} cannot be decoded", ShapeString(m)));
    }
    const float* data = m.ptr<float>();
    const ModelLayout layout = params.layout;
    if (layout == ModelLayout::kYoloV8) {
      if (a - 4 != num_classes) {
        return Unsupported(fmt::format("output {} has {} classes, the model card lists {}",
                                       ShapeString(m), a - 4, num_classes));
      }
      const int n = b;
      for (int i = 0; i < n; ++i) {
        const BestClass best = PickClass(num_classes, params.class_roles,
                                         [&](int k) { return data[(4 + k) * n + i]; });
        Push(out, params, best, best.score, data[i], data[n + i], data[2 * n + i],
             data[3 * n + i]);
      }
      continue;
    }
    if (b - 5 != num_classes) {
      return Unsupported(fmt::format("output {} has {} classes, the model card lists {}",
                                     ShapeString(m), b - 5, num_classes));
    }
    if (layout == ModelLayout::kYolox) {
      int row = 0;
      for (int s : params.strides) {
        const int gw = params.input_size_px.width / s;
        const int gh = params.input_size_px.height / s;
        for (int gy = 0; gy < gh; ++gy) {
          for (int gx = 0; gx < gw; ++gx, ++row) {
            if (row >= a) {
              return Unsupported(fmt::format(
                  "output {} has fewer rows than the YOLOX grid at input {}x{}", ShapeString(m),
                  params.input_size_px.width, params.input_size_px.height));
            }
            const float* r = data + static_cast<size_t>(row) * b;
            const float obj = r[4];
            const BestClass best =
                PickClass(num_classes, params.class_roles, [&](int k) { return r[5 + k]; });
            const float score = obj * best.score;
            if (best.index < 0 || !(score >= params.class_min_score[best.index])) continue;
            Push(out, params, best, score, (r[0] + gx) * s, (r[1] + gy) * s,
                 std::exp(static_cast<double>(r[2])) * s, std::exp(static_cast<double>(r[3])) * s);
          }
        }
      }
      if (row != a) {
        return Unsupported(fmt::format("output {} has {} rows, the YOLOX grid at {}x{} has {}",
                                       ShapeString(m), a, params.input_size_px.width,
                                       params.input_size_px.height, row));
      }
      continue;
    }
    const double sx = layout == ModelLayout::kDarknet ? params.input_size_px.width : 1.0;
    const double sy = layout == ModelLayout::kDarknet ? params.input_size_px.height : 1.0;
    for (int i = 0; i < a; ++i) {
      const float* r = data + static_cast<size_t>(i) * b;
      const BestClass best =
          PickClass(num_classes, params.class_roles, [&](int k) { return r[5 + k]; });
      // OpenCV's Darknet region layer has already multiplied class scores by
      // objectness; YOLOv5 leaves them separate.
      const float score = layout == ModelLayout::kDarknet ? best.score : r[4] * best.score;
      Push(out, params, best, score, r[0] * sx, r[1] * sy, r[2] * sx, r[3] * sy);
    }
  }
  return out;
}

bool IsBallHeadOutput(const cv::Mat& output, int stride, cv::Size input_size_px) {
  return stride > 0 && output.dims == 4 && output.size[0] == 1 && output.size[1] == 5 &&
         output.size[2] == input_size_px.height / stride &&
         output.size[3] == input_size_px.width / stride && output.type() == CV_32F;
}

Result<std::vector<Detection>> DecodeBallHead(const cv::Mat& output, int stride,
                                              cv::Size input_size_px, int class_id,
                                              float min_score) {
  if (!IsBallHeadOutput(output, stride, input_size_px)) {
    return InvalidArgument(fmt::format(
        "ball head output {} does not fit an input of {}x{} at stride {} (expected [1,5,{},{}] "
        "float)",
        ShapeString(output), input_size_px.width, input_size_px.height, stride,
        stride > 0 ? input_size_px.height / stride : 0,
        stride > 0 ? input_size_px.width / stride : 0));
  }
  const int h = output.size[2], w = output.size[3];
  const float* base = output.ptr<float>();
  const size_t plane = static_cast<size_t>(h) * w;
  auto at = [&](int c, int y, int x) { return base[c * plane + static_cast<size_t>(y) * w + x]; };
  std::vector<Detection> out;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float s = at(0, y, x);
      if (!(s >= min_score)) continue;
      bool peak = true;
      for (int dy = -1; dy <= 1 && peak; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if ((dy == 0 && dx == 0) || yy < 0 || xx < 0 || yy >= h || xx >= w) continue;
          // Ties go to the first cell in raster order.
          const float n = at(0, yy, xx);
          if (n > s || (n == s && (dy < 0 || (dy == 0 && dx < 0)))) {
            peak = false;
            break;
          }
        }
      }
      if (!peak) continue;
      const double cx = (x + at(1, y, x)) * stride, cy = (y + at(2, y, x)) * stride;
      const double bw = std::exp(std::clamp(at(3, y, x), -8.0f, 8.0f)) * stride;
      const double bh = std::exp(std::clamp(at(4, y, x), -8.0f, 8.0f)) * stride;
      Detection d;
      d.box = Box{cx - bw / 2, cy - bh / 2, bw, bh};
      d.score = s;
      d.role = Role::kBall;
      d.class_id = class_id;
      out.push_back(d);
    }
  }
  if (out.size() > static_cast<size_t>(kMaxBallHeadCandidates)) {
    std::stable_sort(out.begin(), out.end(),
                     [](const Detection& a, const Detection& b) { return a.score > b.score; });
    out.resize(kMaxBallHeadCandidates);
  }
  return out;
}

}  // namespace touchline
