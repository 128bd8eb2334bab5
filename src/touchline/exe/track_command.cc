// `touchline track`, `touchline eval tracking`, `touchline synth detections`
// (doc/cli.md, section "track, eval tracking, synth detections").
#include <algorithm>
#include <iostream>

#include <fmt/format.h>

#include "touchline/exe/command.h"
#include "touchline/io/mot.h"
#include "touchline/io/soccertrack.h"
#include "touchline/pipeline/synthetic_detections.h"
#include "touchline/pipeline/tracking_eval.h"
#include "touchline/pipeline/tracking_run.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/log.h"

namespace touchline::exe {
namespace {

int RunTrack(const std::vector<std::string>& args) {
  TrackRunOptions options;
  SortOptions& sort = options.tracker.sort;
  ByteTrackOptions& byte = options.tracker.bytetrack;
  std::string detections, tracker = "bytetrack", out, video, seqinfo;
  std::optional<double> fps;
  bool json = false;
  FlagParser parser(
      "touchline track --detections det.txt|detections.jsonl [--tracker sort|bytetrack] [--video V] "
      "[--out results.txt] [tracker options]",
      "Tracks detections with SORT or ByteTrack and writes MOTChallenge results (confirmed tracks only). "
      "With --video, camera motion between frames is estimated (sparse optical flow, BoT-SORT) and "
      "compensated, and frame times come from the video.");
  parser.AddString("detections", &detections, "MOTChallenge det.txt or detections.jsonl (by extension)", true);
  parser.AddString("tracker", &tracker, "sort or bytetrack [bytetrack]");
  parser.AddString("out", &out, "results file (MOTChallenge); default: stdout");
  parser.AddString("video", &video, "the video the detections came from: enables camera-motion compensation");
  parser.AddOptionalDouble("fps", &fps, "frame rate for det.txt timestamps (else --seqinfo or seqinfo.ini)");
  parser.AddString("seqinfo", &seqinfo, "MOTChallenge seqinfo.ini (frame rate and length for det.txt)");
  parser.AddBool("json", &json, "print a run summary as JSON to stdout (needs --out)");
  parser.AddDouble("iou-threshold", &sort.iou_threshold, "sort: minimum IoU of a match [0.3]");
  parser.AddInt("min-hits", &sort.min_hits, "sort: consecutive matches before a track is output [3]");
  parser.AddDouble("max-age-ms", &sort.max_age_ms, "sort: delete a track unmatched for longer, ms [50]");
  parser.AddDouble("min-score", &sort.min_score, "sort: ignore detections below this score [0]");
  parser.AddDouble("high-score", &byte.high_score_threshold, "bytetrack: high-score detection threshold [0.5]");
  parser.AddDouble("low-score", &byte.low_score_threshold, "bytetrack: lowest score used at all [0.1]");
  parser.AddDouble("new-track-score", &byte.new_track_threshold, "bytetrack: minimum score to start a track [0.6]");
  parser.AddDouble("match-distance", &byte.first_match_distance,
                   "bytetrack: max 1 - IoU*score in the first association [0.8]");
  parser.AddDouble("second-match-distance", &byte.second_match_distance,
                   "bytetrack: max 1 - IoU for low-score detections [0.5]");
  parser.AddDouble("unconfirmed-match-distance", &byte.unconfirmed_match_distance,
                   "bytetrack: max distance for one-frame-old tracks [0.7]");
  parser.AddDouble("max-lost-ms", &byte.max_lost_ms, "bytetrack: keep lost tracks this long, ms [1000]");
  parser.AddBool("fuse-score", &byte.fuse_score, "bytetrack: multiply IoU by score (--no-fuse-score: off) [on]");
  parser.AddDouble("reference-interval-ms", &options.tracker.kalman.reference_interval_ms,
                   "Kalman: interval at which the ByteTrack noise weights hold, ms [33.33]");
  parser.AddDouble("cmc-downscale", &options.camera_motion.downscale,
                   "camera motion: shrink frames by this factor first [2]");
  parser.AddInt("cmc-max-width", &options.camera_motion.max_width_px,
                "camera motion: shrink further to at most this width, px (0: no cap) [640]");
  byte.fuse_score = true;
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto kind = TrackerKindFromString(tracker);
  if (!kind) {
    std::cerr << "error: --tracker: '" << tracker << "' is not one of sort, bytetrack\n";
    return kExitUsage;
  }
  if (json && out.empty()) {
    std::cerr << "error: --json needs --out (results would mix with the JSON on stdout)\n";
    return kExitUsage;
  }
  options.tracker.kind = *kind;
  options.fps = fps;
  if (!video.empty()) options.video = video;
  if (!seqinfo.empty()) options.seqinfo = seqinfo;
  auto frames = ReadTrackInput(detections, options);
  if (!frames) return ReportError(frames.error());
  TrackRunSummary summary;
  auto rows = RunTracker(*frames, options, &summary);
  if (!rows) return ReportError(rows.error());
  if (out.empty()) {
    std::vector<MotRow> sorted = *rows;
    std::stable_sort(sorted.begin(), sorted.end(), [](const MotRow& a, const MotRow& b) {
      return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
    });
    for (const MotRow& r : sorted) std::cout << FormatMotRow(r, MotFileKind::kResults) << "\n";
  } else {
    auto status = WriteMotFile(out, std::move(*rows), MotFileKind::kResults);
    if (!status) return ReportError(status.error());
  }
  const double tracker_fps = summary.tracker_seconds > 0 ? summary.frames / summary.tracker_seconds : 0;
  LogInfo("track: {} frames, {} detections, {} tracks, {} rows; tracker {:.0f} fps", summary.frames,
          summary.detections, summary.tracks, summary.output_rows, tracker_fps);
  if (json) {
    OrderedJson j;
    j["tracker"] = ToString(*kind);
    j["frames"] = summary.frames;
    j["detections"] = summary.detections;
    j["tracks"] = summary.tracks;
    j["output_rows"] = summary.output_rows;
    j["camera_motion_frames"] = summary.camera_motion_frames;
    j["camera_motion_failures"] = summary.camera_motion_failures;
    j["tracker_seconds"] = summary.tracker_seconds;
    j["tracker_fps"] = tracker_fps;
    std::cout << j.dump(2) << "\n";
  }
  return kExitOk;
}

void PrintMetricsLine(const std::string& name, const MotMetrics& m) {
  std::cout << fmt::format("{:<22} {:>6.2f} {:>6.2f} {:>6.2f} {:>6.2f} {:>6.2f} {:>6.2f} {:>6} {:>6} {:>6} {:>5}\n",
                           name, 100 * m.hota.MeanHota(), 100 * m.hota.MeanDetA(), 100 * m.hota.MeanAssA(),
                           100 * m.clear.Mota(), 100 * m.clear.Motp(), 100 * m.identity.Idf1(), m.clear.idsw,
                           m.clear.fp, m.clear.fn, m.clear.frag);
}

int RunEvalTracking(const std::vector<std::string>& args) {
  std::string gt, pred, seqinfo, gt_dir, pred_dir, preprocessing = "auto";
  bool json = false;
  FlagParser parser(
      "touchline eval tracking (--gt gt.txt --pred results.txt [--seqinfo seqinfo.ini] | --gt-dir D --pred-dir D) "
      "[--preprocessing auto|mot15|mot17|mot20|none] [--json]",
      "Scores tracker output with TrackEval's MOTChallenge conventions: HOTA (DetA, AssA, LocA over alpha "
      "0.05..0.95), CLEAR (MOTA, MOTP, IDSW, Frag, MT/PT/ML) and Identity (IDF1, IDP, IDR). Percentages 0..100.");
  parser.AddString("gt", &gt, "ground truth, MOTChallenge gt.txt");
  parser.AddString("pred", &pred, "tracker output, MOTChallenge results");
  parser.AddString("seqinfo", &seqinfo, "seqinfo.ini giving the sequence length (default: beside <seq>/gt/)");
  parser.AddString("gt-dir", &gt_dir, "folder of sequences: <seq>/gt/gt.txt (+ seqinfo.ini) or <seq>.txt");
  parser.AddString("pred-dir", &pred_dir, "folder with <seq>.txt tracker output for each gt sequence");
  parser.AddString("preprocessing", &preprocessing,
                   "auto (mot17 when gt has classes, else mot15), mot15, mot17, mot20, none [auto]");
  parser.AddBool("json", &json, "print JSON (doc/formats.md) instead of a table");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  MotEvalOptions options;
  auto p = MotPreprocessingFromString(preprocessing);
  if (!p) {
    std::cerr << "error: --preprocessing: '" << preprocessing << "' is not one of auto, mot15, mot17, mot20, none\n";
    return kExitUsage;
  }
  options.preprocessing = *p;
  const bool files = !gt.empty() || !pred.empty();
  const bool folders = !gt_dir.empty() || !pred_dir.empty();
  if (files == folders || (files && (gt.empty() || pred.empty())) ||
      (folders && (gt_dir.empty() || pred_dir.empty()))) {
    std::cerr << "error: give either --gt and --pred, or --gt-dir and --pred-dir\n\n" << parser.Usage();
    return kExitUsage;
  }
  if (folders && !seqinfo.empty()) {
    std::cerr << "error: --seqinfo applies to --gt/--pred; folders read <seq>/seqinfo.ini\n";
    return kExitUsage;
  }
  TrackingEvalReport report;
  if (files) {
    auto m = EvaluateTrackingFiles(gt, pred, seqinfo.empty() ? std::nullopt : std::optional<std::filesystem::path>(seqinfo),
                                   options);
    if (!m) return ReportError(m.error());
    report.combined = *m;
  } else {
    auto r = EvaluateTrackingFolder(gt_dir, pred_dir, options);
    if (!r) return ReportError(r.error());
    report = std::move(*r);
  }
  if (json) {
    OrderedJson j = files ? MotMetricsToJson(report.combined) : TrackingEvalReportToJson(report);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{:<22} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>5}\n", "sequence", "HOTA",
                           "DetA", "AssA", "MOTA", "MOTP", "IDF1", "IDSW", "FP", "FN", "Frag");
  for (const MotMetrics& m : report.per_sequence) PrintMetricsLine(m.name, m);
  PrintMetricsLine(files ? report.combined.name : "COMBINED", report.combined);
  return kExitOk;
}

int RunSynthDetections(const std::vector<std::string>& args) {
  SynthDetectionsOptions options;
  std::string gt, out, gt_out;
  long long seed = static_cast<long long>(options.seed);
  FlagParser parser(
      "touchline synth detections --gt gt.txt|bbdf.csv --out det.txt [--gt-out gt.txt] [--miss-rate 0.1] "
      "[--jitter-px 2] [--fp-rate 0.05] [--seed 1]",
      "Makes detector-like MOTChallenge detections from ground-truth boxes with seeded misses, jitter and "
      "false positives. --gt is a MOTChallenge gt.txt or a SoccerTrack bbdf CSV (detected by its TeamID header).");
  parser.AddString("gt", &gt, "ground truth: MOTChallenge gt.txt or SoccerTrack bbdf CSV", true);
  parser.AddString("out", &out, "detections to write (MOTChallenge det.txt)", true);
  parser.AddString("gt-out", &gt_out, "also write the ground truth as MOTChallenge gt.txt (for eval tracking)");
  parser.AddDouble("miss-rate", &options.miss_rate, "probability a box is missed [0.1]");
  parser.AddDouble("jitter-px", &options.jitter_px, "std of Gaussian noise on each box coordinate, px [2]");
  parser.AddDouble("fp-rate", &options.fp_rate, "false positives per frame per ground-truth box [0.05]");
  parser.AddInt64("seed", &seed, "random seed [1]");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  options.seed = static_cast<std::uint64_t>(seed);
  auto text = ReadFileToString(gt);
  if (!text) return ReportError(text.error());
  auto rows = LooksLikeSoccerTrackBoxes(*text) ? ParseSoccerTrackBoxes(*text, gt) : ParseMot(*text, gt);
  if (!rows) return ReportError(rows.error());
  auto det = SynthesizeDetections(*rows, options);
  if (!det) return ReportError(det.error());
  if (!gt_out.empty()) {
    auto s = WriteMotFile(gt_out, *rows, MotFileKind::kGroundTruth);
    if (!s) return ReportError(s.error());
  }
  auto s = WriteMotFile(out, std::move(*det), MotFileKind::kDetections);
  if (!s) return ReportError(s.error());
  LogInfo("synth detections: {} ground-truth boxes -> {}", rows->size(), out);
  return kExitOk;
}

}  // namespace

TL_REGISTER_COMMAND("track", "track detections with SORT or ByteTrack (MOTChallenge results)", RunTrack);
TL_REGISTER_SUBCOMMAND("eval", "tracking", "score tracker output: HOTA, CLEAR, Identity (TrackEval)",
                       RunEvalTracking);
TL_REGISTER_SUBCOMMAND("synth", "detections", "detector-like boxes from ground truth (misses, jitter, FPs)",
                       RunSynthDetections);

}  // namespace touchline::exe
