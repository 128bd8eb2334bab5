#include "touchline/metrics/mot_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "touchline/math/linear_assignment.h"

namespace touchline {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // numpy finfo('float').eps
constexpr double kMatchIoU = 0.5;  // TrackEval's fixed CLEAR/Identity threshold.

// MOTChallenge class ids (TrackEval's class_name_to_class_id).
constexpr int kPedestrian = 1;
constexpr int kPersonOnVehicle = 2;
constexpr int kNonMotVehicle = 6;
constexpr int kStaticPerson = 7;
constexpr int kDistractor = 8;
constexpr int kReflection = 12;
constexpr int kMaxClass = 13;

// A time step after preprocessing: contiguous ids and the IoU matrix
// (rows gt, columns tracker).
struct Step {
  std::vector<int> gt;
  std::vector<int> pred;
  CostMatrix iou;
};

struct Prepared {
  std::vector<Step> steps;
  int num_gt_ids = 0;
  int num_pred_ids = 0;
  std::int64_t num_gt_dets = 0;
  std::int64_t num_pred_dets = 0;
  std::int64_t pred_removed = 0;
  MotPreprocessing mode = MotPreprocessing::kAuto;
};

CostMatrix IouMatrix(const std::vector<MotObject>& gt, const std::vector<MotObject>& pred) {
  CostMatrix m(static_cast<int>(gt.size()), static_cast<int>(pred.size()));
  for (int i = 0; i < m.rows; ++i) {
    for (int j = 0; j < m.cols; ++j) m.at(i, j) = IoU(gt[i].box, pred[j].box);
  }
  return m;
}

// Maximum-score assignment (TrackEval: linear_sum_assignment(-score)).
std::vector<std::pair<int, int>> MaxScorePairs(const CostMatrix& score) {
  CostMatrix cost(score.rows, score.cols);
  for (size_t k = 0; k < score.values.size(); ++k) cost.values[k] = -score.values[k];
  return SolveLinearAssignment(cost).Pairs();
}

Status CheckUniqueIds(const std::vector<MotObject>& objects, std::string_view what,
                      std::string_view seq, int frame) {
  std::vector<std::int64_t> ids;
  ids.reserve(objects.size());
  for (const MotObject& o : objects) ids.push_back(o.id);
  std::sort(ids.begin(), ids.end());
  auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end()) {
    return InvalidArgument(fmt::format("sequence {} frame {}: {} id {} appears more than once", seq,
                                       frame, what, *dup));
  }
  return OkStatus();
}

Result<Prepared> Preprocess(const MotSequence& seq, MotPreprocessing mode) {
  if (mode == MotPreprocessing::kAuto) {
    bool all_classes = true;
    for (const MotFrame& f : seq.frames) {
      for (const MotObject& g : f.gt)
        all_classes = all_classes && g.class_id >= 1 && g.class_id <= kMaxClass;
    }
    mode = all_classes ? MotPreprocessing::kMot17 : MotPreprocessing::kMot15;
  }
  const bool use_classes = mode == MotPreprocessing::kMot17 || mode == MotPreprocessing::kMot20;
  std::vector<int> distractors = {kPersonOnVehicle, kStaticPerson, kDistractor, kReflection};
  if (mode == MotPreprocessing::kMot20) distractors.push_back(kNonMotVehicle);

  Prepared out;
  out.mode = mode;
  std::vector<std::vector<std::int64_t>> gt_raw(seq.frames.size()), pred_raw(seq.frames.size());
  out.steps.resize(seq.frames.size());
  for (size_t t = 0; t < seq.frames.size(); ++t) {
    const MotFrame& f = seq.frames[t];
    const int frame = static_cast<int>(t) + 1;
    TL_RETURN_IF_ERROR(CheckUniqueIds(f.pred, "tracker", seq.name, frame));
    TL_RETURN_IF_ERROR(CheckUniqueIds(f.gt, "ground-truth", seq.name, frame));
    for (const MotObject& p : f.pred) {
      if (p.class_id > kPedestrian) {
        return InvalidArgument(
            fmt::format("sequence {} frame {}: tracker box of id {} has class {}; evaluation is "
                        "only valid for the "
                        "pedestrian class (1, or -1 for none)",
                        seq.name, frame, p.id, p.class_id));
      }
    }
    CostMatrix iou = IouMatrix(f.gt, f.pred);
    std::vector<char> remove_pred(f.pred.size(), 0);
    if (use_classes && !f.gt.empty() && !f.pred.empty()) {
      for (const MotObject& g : f.gt) {
        if (g.class_id < 1 || g.class_id > kMaxClass) {
          return InvalidArgument(
              fmt::format("sequence {} frame {}: ground-truth id {} has class {}, not a "
                          "MOTChallenge class 1..13 "
                          "(use MOT15 preprocessing for files without classes)",
                          seq.name, frame, g.id, g.class_id));
        }
      }
      CostMatrix score = iou;
      for (double& v : score.values) {
        if (v < kMatchIoU - kEps) v = 0;
      }
      for (auto [r, c] : MaxScorePairs(score)) {
        if (!(score.at(r, c) > kEps)) continue;
        if (std::find(distractors.begin(), distractors.end(), f.gt[r].class_id) !=
            distractors.end()) {
          remove_pred[c] = 1;
        }
      }
    }
    std::vector<int> keep_gt, keep_pred;
    for (size_t i = 0; i < f.gt.size(); ++i) {
      const MotObject& g = f.gt[i];
      const bool considered = static_cast<int>(g.conf) != 0;
      if (considered && (!use_classes || g.class_id == kPedestrian))
        keep_gt.push_back(static_cast<int>(i));
    }
    for (size_t j = 0; j < f.pred.size(); ++j) {
      if (remove_pred[j]) {
        ++out.pred_removed;
      } else {
        keep_pred.push_back(static_cast<int>(j));
      }
    }
    Step& step = out.steps[t];
    step.iou = CostMatrix(static_cast<int>(keep_gt.size()), static_cast<int>(keep_pred.size()));
    for (size_t i = 0; i < keep_gt.size(); ++i) {
      gt_raw[t].push_back(f.gt[keep_gt[i]].id);
      for (size_t j = 0; j < keep_pred.size(); ++j) {
        step.iou.at(static_cast<int>(i), static_cast<int>(j)) = iou.at(keep_gt[i], keep_pred[j]);
      }
    }
    for (int j : keep_pred) pred_raw[t].push_back(f.pred[j].id);
    out.num_gt_dets += static_cast<std::int64_t>(keep_gt.size());
    out.num_pred_dets += static_cast<std::int64_t>(keep_pred.size());
  }
  // Relabel ids to 0..n-1 in increasing order of the original id.
  auto relabel = [&](const std::vector<std::vector<std::int64_t>>& raw,
                     std::vector<int> Step::*field) {
    std::map<std::int64_t, int> map;
    for (const auto& ids : raw) {
      for (std::int64_t id : ids) map.emplace(id, 0);
    }
    int next = 0;
    for (auto& [id, index] : map) index = next++;
    for (size_t t = 0; t < raw.size(); ++t) {
      for (std::int64_t id : raw[t]) (out.steps[t].*field).push_back(map[id]);
    }
    return next;
  };
  out.num_gt_ids = relabel(gt_raw, &Step::gt);
  out.num_pred_ids = relabel(pred_raw, &Step::pred);
  return out;
}

ClearMetrics ComputeClear(const Prepared& d) {
  ClearMetrics res;
  if (d.num_pred_dets == 0) {
    res.fn = d.num_gt_dets;
    res.ml = d.num_gt_ids;
    return res;
  }
  if (d.num_gt_dets == 0) {
    res.fp = d.num_pred_dets;
    return res;
  }
  const int n = d.num_gt_ids;
  std::vector<std::int64_t> gt_count(n, 0), matched_count(n, 0), frag_count(n, 0);
  // Last tracker id ever matched to each gt id (for IDSW) and the one matched
  // in the previous scored time step (for the matching bonus and Frag).
  constexpr int kNone = -1;
  std::vector<int> last_id(n, kNone), prev_step_id(n, kNone);
  for (const Step& s : d.steps) {
    if (s.gt.empty()) {
      res.fp += static_cast<std::int64_t>(s.pred.size());
      continue;
    }
    if (s.pred.empty()) {
      res.fn += static_cast<std::int64_t>(s.gt.size());
      for (int g : s.gt) ++gt_count[g];
      continue;
    }
    CostMatrix score(s.iou.rows, s.iou.cols);
    for (int i = 0; i < score.rows; ++i) {
      for (int j = 0; j < score.cols; ++j) {
        const double sim = s.iou.at(i, j);
        const double continuing = prev_step_id[s.gt[i]] == s.pred[j] ? 1000.0 : 0.0;
        score.at(i, j) = sim < kMatchIoU - kEps ? 0.0 : continuing + sim;
      }
    }
    std::vector<std::pair<int, int>> matches;
    for (auto [r, c] : MaxScorePairs(score)) {
      if (score.at(r, c) > kEps) matches.emplace_back(r, c);
    }
    for (auto [r, c] : matches) {
      const int g = s.gt[r];
      if (last_id[g] != kNone && last_id[g] != s.pred[c]) ++res.idsw;
    }
    for (int g : s.gt) ++gt_count[g];
    std::vector<int> now(n, kNone);
    for (auto [r, c] : matches) {
      const int g = s.gt[r];
      ++matched_count[g];
      last_id[g] = s.pred[c];
      now[g] = s.pred[c];
      res.motp_sum += s.iou.at(r, c);
    }
    for (int g = 0; g < n; ++g) {
      if (prev_step_id[g] == kNone && now[g] != kNone) ++frag_count[g];
    }
    prev_step_id = std::move(now);
    const auto num_matches = static_cast<std::int64_t>(matches.size());
    res.tp += num_matches;
    res.fn += static_cast<std::int64_t>(s.gt.size()) - num_matches;
    res.fp += static_cast<std::int64_t>(s.pred.size()) - num_matches;
  }
  for (int g = 0; g < n; ++g) {
    if (gt_count[g] == 0) continue;
    const double ratio = static_cast<double>(matched_count[g]) / static_cast<double>(gt_count[g]);
    if (ratio > 0.8) {
      ++res.mt;
    } else if (ratio >= 0.2) {
      ++res.pt;
    }
    if (frag_count[g] > 0) res.frag += frag_count[g] - 1;
  }
  res.ml = n - res.mt - res.pt;
  res.frames = static_cast<std::int64_t>(d.steps.size());
  return res;
}

IdentityMetrics ComputeIdentity(const Prepared& d) {
  IdentityMetrics res;
  if (d.num_pred_dets == 0) {
    res.idfn = d.num_gt_dets;
    return res;
  }
  if (d.num_gt_dets == 0) {
    res.idfp = d.num_pred_dets;
    return res;
  }
  // TrackEval solves a (G+T) x (G+T) problem with dummy nodes; its optimum is
  // the G x T matching that maximises the number of frames in which matched
  // ids overlap with IoU >= 0.5 (IDTP), since IDFN + IDFP = |gt| + |pred| - 2 IDTP.
  CostMatrix overlap(d.num_gt_ids, d.num_pred_ids, 0.0);
  for (const Step& s : d.steps) {
    for (int i = 0; i < s.iou.rows; ++i) {
      for (int j = 0; j < s.iou.cols; ++j) {
        if (s.iou.at(i, j) >= kMatchIoU) overlap.at(s.gt[i], s.pred[j]) += 1.0;
      }
    }
  }
  double idtp = 0;
  for (auto [r, c] : MaxScorePairs(overlap)) idtp += overlap.at(r, c);
  res.idtp = static_cast<std::int64_t>(std::llround(idtp));
  res.idfn = d.num_gt_dets - res.idtp;
  res.idfp = d.num_pred_dets - res.idtp;
  return res;
}

HotaMetrics ComputeHota(const Prepared& d) {
  HotaMetrics res;
  if (d.num_pred_dets == 0 || d.num_gt_dets == 0) {
    res.fn.fill(static_cast<double>(d.num_pred_dets == 0 ? d.num_gt_dets : 0));
    res.fp.fill(static_cast<double>(d.num_pred_dets == 0 ? 0 : d.num_pred_dets));
    res.loc_a.fill(1.0);
    return res;
  }
  const int ng = d.num_gt_ids, np = d.num_pred_ids;
  CostMatrix potential(ng, np, 0.0);
  std::vector<double> gt_count(ng, 0.0), pred_count(np, 0.0);
  for (const Step& s : d.steps) {
    const CostMatrix& sim = s.iou;
    std::vector<double> row_sum(sim.rows, 0.0), col_sum(sim.cols, 0.0);
    for (int i = 0; i < sim.rows; ++i) {
      for (int j = 0; j < sim.cols; ++j) {
        row_sum[i] += sim.at(i, j);
        col_sum[j] += sim.at(i, j);
      }
    }
    for (int i = 0; i < sim.rows; ++i) {
      for (int j = 0; j < sim.cols; ++j) {
        const double denom = row_sum[i] + col_sum[j] - sim.at(i, j);
        if (denom > kEps) potential.at(s.gt[i], s.pred[j]) += sim.at(i, j) / denom;
      }
    }
    for (int g : s.gt) gt_count[g] += 1;
    for (int p : s.pred) pred_count[p] += 1;
  }
  CostMatrix alignment(ng, np);
  for (int g = 0; g < ng; ++g) {
    for (int p = 0; p < np; ++p) {
      alignment.at(g, p) = potential.at(g, p) / (gt_count[g] + pred_count[p] - potential.at(g, p));
    }
  }
  // Matches per (gt id, tracker id) pair and alpha, kept sparse.
  std::vector<std::map<std::pair<int, int>, double>> matches(kHotaAlphas);
  HotaArray loc_sum{};
  for (const Step& s : d.steps) {
    if (s.gt.empty()) {
      for (double& v : res.fp) v += static_cast<double>(s.pred.size());
      continue;
    }
    if (s.pred.empty()) {
      for (double& v : res.fn) v += static_cast<double>(s.gt.size());
      continue;
    }
    CostMatrix score(s.iou.rows, s.iou.cols);
    for (int i = 0; i < score.rows; ++i) {
      for (int j = 0; j < score.cols; ++j)
        score.at(i, j) = alignment.at(s.gt[i], s.pred[j]) * s.iou.at(i, j);
    }
    const std::vector<std::pair<int, int>> pairs = MaxScorePairs(score);
    for (int a = 0; a < kHotaAlphas; ++a) {
      const double alpha = HotaAlpha(a);
      double num_matches = 0;
      for (auto [r, c] : pairs) {
        const double sim = s.iou.at(r, c);
        if (sim < alpha - kEps) continue;
        num_matches += 1;
        loc_sum[a] += sim;
        matches[a][{s.gt[r], s.pred[c]}] += 1;
      }
      res.tp[a] += num_matches;
      res.fn[a] += static_cast<double>(s.gt.size()) - num_matches;
      res.fp[a] += static_cast<double>(s.pred.size()) - num_matches;
    }
  }
  for (int a = 0; a < kHotaAlphas; ++a) {
    double ass_a = 0, ass_re = 0, ass_pr = 0;
    for (const auto& [key, count] : matches[a]) {
      const double gc = gt_count[key.first], pc = pred_count[key.second];
      ass_a += count * count / std::max(1.0, gc + pc - count);
      ass_re += count * count / std::max(1.0, gc);
      ass_pr += count * count / std::max(1.0, pc);
    }
    const double tp = std::max(1.0, res.tp[a]);
    res.ass_a[a] = ass_a / tp;
    res.ass_re[a] = ass_re / tp;
    res.ass_pr[a] = ass_pr / tp;
    res.loc_a[a] = std::max(1e-10, loc_sum[a]) / std::max(1e-10, res.tp[a]);
  }
  return res;
}

double Ratio(double num, double den) { return num / std::max(1.0, den); }

double Mean(const HotaArray& a) { return std::accumulate(a.begin(), a.end(), 0.0) / kHotaAlphas; }

}  // namespace

std::string_view ToString(MotPreprocessing p) {
  switch (p) {
    case MotPreprocessing::kAuto:
      return "auto";
    case MotPreprocessing::kMot15:
      return "mot15";
    case MotPreprocessing::kMot17:
      return "mot17";
    case MotPreprocessing::kMot20:
      return "mot20";
    case MotPreprocessing::kNone:
      return "none";
  }
  return "auto";
}

std::optional<MotPreprocessing> MotPreprocessingFromString(std::string_view name) {
  for (MotPreprocessing p :
       {MotPreprocessing::kAuto, MotPreprocessing::kMot15, MotPreprocessing::kMot17,
        MotPreprocessing::kMot20, MotPreprocessing::kNone}) {
    if (ToString(p) == name) return p;
  }
  return std::nullopt;
}

Status MotEvalOptions::Validate() const {
  switch (preprocessing) {
    case MotPreprocessing::kAuto:
    case MotPreprocessing::kMot15:
    case MotPreprocessing::kMot17:
    case MotPreprocessing::kMot20:
    case MotPreprocessing::kNone:
      return OkStatus();
  }
  return InvalidArgument("mot eval option preprocessing: unknown value");
}

double HotaAlpha(int a) { return 0.05 + a * 0.05; }

double ClearMetrics::Mota() const {
  return Ratio(static_cast<double>(tp - fp - idsw), static_cast<double>(tp + fn));
}
double ClearMetrics::Moda() const {
  return Ratio(static_cast<double>(tp - fp), static_cast<double>(tp + fn));
}
double ClearMetrics::Motp() const { return Ratio(motp_sum, static_cast<double>(tp)); }
double ClearMetrics::Recall() const {
  return Ratio(static_cast<double>(tp), static_cast<double>(tp + fn));
}
double ClearMetrics::Precision() const {
  return Ratio(static_cast<double>(tp), static_cast<double>(tp + fp));
}

double IdentityMetrics::Idr() const {
  return Ratio(static_cast<double>(idtp), static_cast<double>(idtp + idfn));
}
double IdentityMetrics::Idp() const {
  return Ratio(static_cast<double>(idtp), static_cast<double>(idtp + idfp));
}
double IdentityMetrics::Idf1() const {
  return Ratio(static_cast<double>(idtp),
               idtp + 0.5 * static_cast<double>(idfp) + 0.5 * static_cast<double>(idfn));
}

HotaArray HotaMetrics::DetA() const {
  HotaArray out;
  for (int a = 0; a < kHotaAlphas; ++a) out[a] = Ratio(tp[a], tp[a] + fn[a] + fp[a]);
  return out;
}
HotaArray HotaMetrics::DetRe() const {
  HotaArray out;
  for (int a = 0; a < kHotaAlphas; ++a) out[a] = Ratio(tp[a], tp[a] + fn[a]);
  return out;
}
HotaArray HotaMetrics::DetPr() const {
  HotaArray out;
  for (int a = 0; a < kHotaAlphas; ++a) out[a] = Ratio(tp[a], tp[a] + fp[a]);
  return out;
}
HotaArray HotaMetrics::Hota() const {
  HotaArray det = DetA(), out;
  for (int a = 0; a < kHotaAlphas; ++a) out[a] = std::sqrt(det[a] * ass_a[a]);
  return out;
}
double HotaMetrics::MeanHota() const { return Mean(Hota()); }
double HotaMetrics::MeanDetA() const { return Mean(DetA()); }
double HotaMetrics::MeanAssA() const { return Mean(ass_a); }
double HotaMetrics::MeanLocA() const { return Mean(loc_a); }
double HotaMetrics::MeanDetRe() const { return Mean(DetRe()); }
double HotaMetrics::MeanDetPr() const { return Mean(DetPr()); }
double HotaMetrics::MeanAssRe() const { return Mean(ass_re); }
double HotaMetrics::MeanAssPr() const { return Mean(ass_pr); }

Result<MotMetrics> EvaluateMotSequence(const MotSequence& sequence, const MotEvalOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(Prepared d, Preprocess(sequence, options.preprocessing));
  MotMetrics m;
  m.name = sequence.name;
  m.gt_dets = d.num_gt_dets;
  m.pred_dets = d.num_pred_dets;
  m.gt_ids = d.num_gt_ids;
  m.pred_ids = d.num_pred_ids;
  m.pred_removed = d.pred_removed;
  m.preprocessing = d.mode;
  m.clear = ComputeClear(d);
  m.identity = ComputeIdentity(d);
  m.hota = ComputeHota(d);
  return m;
}

MotMetrics CombineMotMetrics(const std::vector<MotMetrics>& all) {
  MotMetrics out;
  out.name = "COMBINED";
  out.sequences = 0;
  HotaArray loc_weighted{}, ass_a{}, ass_re{}, ass_pr{};
  for (const MotMetrics& m : all) {
    out.sequences += m.sequences;
    out.gt_dets += m.gt_dets;
    out.pred_dets += m.pred_dets;
    out.gt_ids += m.gt_ids;
    out.pred_ids += m.pred_ids;
    out.pred_removed += m.pred_removed;
    ClearMetrics& c = out.clear;
    c.tp += m.clear.tp;
    c.fn += m.clear.fn;
    c.fp += m.clear.fp;
    c.idsw += m.clear.idsw;
    c.mt += m.clear.mt;
    c.pt += m.clear.pt;
    c.ml += m.clear.ml;
    c.frag += m.clear.frag;
    c.frames += m.clear.frames;
    c.motp_sum += m.clear.motp_sum;
    out.identity.idtp += m.identity.idtp;
    out.identity.idfn += m.identity.idfn;
    out.identity.idfp += m.identity.idfp;
    for (int a = 0; a < kHotaAlphas; ++a) {
      out.hota.tp[a] += m.hota.tp[a];
      out.hota.fn[a] += m.hota.fn[a];
      out.hota.fp[a] += m.hota.fp[a];
      ass_a[a] += m.hota.ass_a[a] * m.hota.tp[a];
      ass_re[a] += m.hota.ass_re[a] * m.hota.tp[a];
      ass_pr[a] += m.hota.ass_pr[a] * m.hota.tp[a];
      loc_weighted[a] += m.hota.loc_a[a] * m.hota.tp[a];
    }
  }
  for (int a = 0; a < kHotaAlphas; ++a) {
    out.hota.ass_a[a] = Ratio(ass_a[a], out.hota.tp[a]);
    out.hota.ass_re[a] = Ratio(ass_re[a], out.hota.tp[a]);
    out.hota.ass_pr[a] = Ratio(ass_pr[a], out.hota.tp[a]);
    out.hota.loc_a[a] = std::max(1e-10, loc_weighted[a]) / std::max(1e-10, out.hota.tp[a]);
  }
  return out;
}

OrderedJson MotMetricsToJson(const MotMetrics& m) {
  OrderedJson j;
  const HotaMetrics& h = m.hota;
  const ClearMetrics& c = m.clear;
  const IdentityMetrics& id = m.identity;
  j["sequences"] = m.sequences;
  j["HOTA"] = 100 * h.MeanHota();
  j["DetA"] = 100 * h.MeanDetA();
  j["AssA"] = 100 * h.MeanAssA();
  j["LocA"] = 100 * h.MeanLocA();
  j["DetRe"] = 100 * h.MeanDetRe();
  j["DetPr"] = 100 * h.MeanDetPr();
  j["AssRe"] = 100 * h.MeanAssRe();
  j["AssPr"] = 100 * h.MeanAssPr();
  j["MOTA"] = 100 * c.Mota();
  j["MOTP"] = 100 * c.Motp();
  j["MODA"] = 100 * c.Moda();
  j["IDF1"] = 100 * id.Idf1();
  j["IDP"] = 100 * id.Idp();
  j["IDR"] = 100 * id.Idr();
  j["Recall"] = 100 * c.Recall();
  j["Precision"] = 100 * c.Precision();
  j["IDSW"] = c.idsw;
  j["FP"] = c.fp;
  j["FN"] = c.fn;
  j["TP"] = c.tp;
  j["Frag"] = c.frag;
  j["MT"] = c.mt;
  j["PT"] = c.pt;
  j["ML"] = c.ml;
  j["IDTP"] = id.idtp;
  j["IDFP"] = id.idfp;
  j["IDFN"] = id.idfn;
  j["GT_IDs"] = m.gt_ids;
  j["Pred_IDs"] = m.pred_ids;
  j["GT_Dets"] = m.gt_dets;
  j["Pred_Dets"] = m.pred_dets;
  j["Pred_Removed"] = m.pred_removed;
  j["Frames"] = c.frames;
  if (m.preprocessing != MotPreprocessing::kAuto) j["preprocessing"] = ToString(m.preprocessing);
  return j;
}

}  // namespace touchline
