// `touchline events` (events from tracking data by the rule engine) and
// `touchline eval events` (detected events against reference events:
// optimal one-to-one matching within a tolerance, per type P/R/F1).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "touchline/events/event.h"
#include "touchline/events/kick_classifier.h"
#include "touchline/events/learned_engine.h"
#include "touchline/events/metrica_events.h"
#include "touchline/events/rule_engine.h"
#include "touchline/events/synthetic_match.h"
#include "touchline/exe/command.h"
#include "touchline/io/event_tracking.h"
#include "touchline/metrics/event_eval.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

namespace fs = std::filesystem;

// "1,2,7" or ranges "1-20"; nullopt (after printing the error) when malformed.
std::optional<std::vector<long long>> ParseSeeds(const std::string& flag, const std::string& text) {
  std::vector<long long> seeds;
  for (const auto& part : Split(text, ',')) {
    const auto dash = part.find('-', 1);
    auto a = ParseInt(dash == std::string::npos ? part : part.substr(0, dash));
    auto b = dash == std::string::npos ? a : ParseInt(part.substr(dash + 1));
    if (!a || !b || *b < *a || *b - *a > 10000) {
      std::cerr << "error: --" << flag << ": '" << part << "' is not an integer or a range A-B\n";
      return std::nullopt;
    }
    for (long long v = *a; v <= *b; ++v) seeds.push_back(v);
  }
  return seeds;
}

// Per-frame features and labels of seeded synthetic matches.
struct LabelledMatch {
  events::SyntheticMatch match;
  events::FrameFeatures features;
  std::vector<std::vector<int>> labels;
};

Result<LabelledMatch> LabelMatch(long long seed, double minutes) {
  events::SyntheticMatchOptions so;
  so.seed = static_cast<std::uint64_t>(seed);
  so.minutes = minutes;
  TL_ASSIGN_OR_RETURN(auto match, events::GenerateSyntheticMatch(so));
  LabelledMatch m{std::move(match), {}, {}};
  m.features = events::ComputeFrameFeatures(m.match.tracking);
  m.labels = events::FrameLabels(m.match.tracking, m.features, m.match.events);
  return m;
}

// Thresholds of the learned engine, chosen on validation matches: for each
// class on its own (the others at 0.5), the threshold of a grid that gives
// the best F1 of that class's events (tolerance 1 s).
Result<events::LearnedDecodeOptions> ChooseThresholds(const events::LearnedEventModel& model,
                                                      const std::vector<LabelledMatch>& valid,
                                                      OrderedJson* report) {
  std::vector<std::vector<std::vector<std::vector<float>>>> probs;
  for (const auto& m : valid) probs.push_back(model.Probabilities(m.features));
  events::LearnedDecodeOptions best = events::DefaultLearnedDecode();
  for (int h = 0; h < events::kNumLearnedHeads; ++h) {
    const auto& classes = events::LearnedClasses(static_cast<events::LearnedHead>(h));
    for (size_t c = 1; c <= classes.size(); ++c) {
      const std::string type(events::ToString(classes[c - 1]));
      double best_f1 = -1;
      std::vector<double> plateau;
      for (double t = 0.2; t <= 0.901; t += 0.05) {
        events::LearnedDecodeOptions d = events::DefaultLearnedDecode();
        d.thresholds[static_cast<size_t>(h)][c] = t;
        int gt = 0, pred = 0, tp = 0;
        for (size_t k = 0; k < valid.size(); ++k) {
          TL_ASSIGN_OR_RETURN(auto ev, events::DecodeLearnedEvents(valid[k].match.tracking,
                                                                   valid[k].features, probs[k], d));
          std::vector<ScoredEvent> g, p;
          for (const auto& e : valid[k].match.events)
            if (events::ToString(e.type) == type) g.push_back({type, e.start_s});
          for (const auto& e : ev)
            if (events::ToString(e.type) == type) p.push_back({type, e.start_s});
          EventEvalOptions eo;
          eo.types = {type};
          TL_ASSIGN_OR_RETURN(auto r, EvaluateEvents(g, p, eo));
          gt += r.types[type].gt;
          pred += r.types[type].pred;
          tp += r.types[type].tp;
        }
        const double f1 = gt + pred > 0 ? 2.0 * tp / (gt + pred) : 0;
        if (f1 > best_f1 + 1e-9) {
          best_f1 = f1;
          plateau.clear();
        }
        if (f1 > best_f1 - 1e-9) plateau.push_back(t);
      }
      // The middle of the thresholds that reach the best F1.
      const double best_t = plateau[plateau.size() / 2];
      best.thresholds[static_cast<size_t>(h)][c] = best_t;
      if (report) (*report)[type] = {{"threshold", best_t}, {"validation_f1", best_f1}};
    }
  }
  return best;
}

int RunEventsTrainLearned(const std::string& out, const std::string& seeds_text,
                          const std::string& valid_text, double minutes,
                          const events::LearnedTrainingOptions& options) {
  auto seeds = ParseSeeds("seeds", seeds_text);
  auto valid_seeds = ParseSeeds("valid-seeds", valid_text);
  if (!seeds || !valid_seeds) return kExitUsage;
  for (long long v : *valid_seeds) {
    if (std::find(seeds->begin(), seeds->end(), v) != seeds->end()) {
      std::cerr << "error: --valid-seeds: seed " << v << " is also a training seed\n";
      return kExitUsage;
    }
  }
  std::vector<events::FrameFeatures> features;
  std::vector<std::vector<std::vector<int>>> labels;
  for (long long seed : *seeds) {
    auto m = LabelMatch(seed, minutes);
    if (!m) return ReportError(m.error());
    features.push_back(std::move(m->features));
    labels.push_back(std::move(m->labels));
  }
  events::LearnedTrainingSummary summary;
  auto model = events::LearnedEventModel::Train(features, labels, options, &summary);
  if (!model) return ReportError(model.error());
  features.clear();
  std::vector<LabelledMatch> valid;
  for (long long seed : *valid_seeds) {
    auto m = LabelMatch(seed, minutes);
    if (!m) return ReportError(m.error());
    valid.push_back(std::move(*m));
  }
  OrderedJson chosen = OrderedJson::object();
  if (!valid.empty()) {
    auto decode = ChooseThresholds(**model, valid, &chosen);
    if (!decode) return ReportError(decode.error());
    (*model)->set_decode(*decode);
  }
  OrderedJson card;
  card["training_data"] =
      fmt::format("touchline synth match, seeds {}, {} min each", seeds_text, minutes);
  card["validation_data"] = valid.empty()
                                ? std::string("none (thresholds 0.5)")
                                : fmt::format(
                                      "touchline synth match, seeds {}, {} min each: thresholds "
                                      "chosen per class for the best F1 (tolerance 1 s)",
                                      valid_text, minutes);
  card["rows"] = summary.rows;
  card["class_counts"] = summary.class_counts;
  card["class_priors"] = summary.priors;
  card["negative_stride"] = options.negative_stride;
  card["trees"] = options.trees;
  card["max_depth"] = options.max_depth;
  card["seed"] = options.seed;
  card["validation"] = chosen;
  card["intended_use"] =
      "`touchline events --engine learned` on provider-like tracking (players and ball in "
      "pitch metres at about 25 Hz); trained on synthetic matches only (no tracking noise), "
      "so check it on real labelled tracking before trusting it";
  if (auto s = (*model)->Save(out, card); !s) return ReportError(s.error());
  std::cout << card.dump(2) << "\n";
  return kExitOk;
}

int RunEventsTrain(const std::vector<std::string>& args) {
  std::string seeds_text = "1-20", valid_text = "21-24", out, engine = "hybrid";
  double minutes = 15;
  events::KickTrainingOptions options;
  events::LearnedTrainingOptions learned;
  FlagParser parser(
      "touchline events train --out MODEL.yml [--engine hybrid|learned] [--seeds 1-20] "
      "[--valid-seeds 21-24] [--minutes 15] [--trees N] [--max-depth D]",
      "Trains a learned event model on seeded synthetic matches and writes it with "
      "MODEL.card.json (doc/events.md): --engine hybrid (default), the hybrid's shot "
      "classifier at kicks; --engine learned, the standalone learned engine (per-frame "
      "sliding-window features, two random forests, thresholds chosen on --valid-seeds).");
  parser.AddString("out", &out, "model file to write (OpenCV YAML)", true);
  parser.AddString("engine", &engine, "hybrid (default) or learned");
  parser.AddString(
      "seeds", &seeds_text,
      "synthetic match seeds: a list and/or ranges, e.g. 1-20 or 1,4,9 (default 1-20)");
  parser.AddString("valid-seeds", &valid_text,
                   "learned: seeds of the matches the thresholds are chosen on (default 21-24); "
                   "must not overlap --seeds");
  parser.AddDouble("minutes", &minutes, "minutes per synthetic match (default 15)");
  int trees = 0, depth = 0;
  parser.AddInt("trees", &trees, "forest size (default 100 hybrid, 60 learned)");
  parser.AddInt("max-depth", &depth, "tree depth (default 8 hybrid, 12 learned)");
  double shot_probability = events::SyntheticMatchOptions{}.shot_probability_in_range;
  parser.AddDouble("shot-probability", &shot_probability,
                   "hybrid: generator's chance that a kick within 28 m of goal is a shot "
                   "(default 0.35)");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (engine == "learned") {
    if (trees > 0) learned.trees = trees;
    if (depth > 0) learned.max_depth = depth;
    return RunEventsTrainLearned(out, seeds_text, valid_text, minutes, learned);
  }
  if (engine != "hybrid") {
    std::cerr << "error: --engine: expected hybrid or learned, got '" << engine << "'\n";
    return kExitUsage;
  }
  if (trees > 0) options.trees = trees;
  if (depth > 0) options.max_depth = depth;
  auto seeds = ParseSeeds("seeds", seeds_text);
  if (!seeds) return kExitUsage;
  std::vector<events::KickFeatures> kicks;
  std::vector<int> labels;
  for (long long seed : *seeds) {
    events::SyntheticMatchOptions so;
    so.seed = static_cast<std::uint64_t>(seed);
    so.minutes = minutes;
    so.shot_probability_in_range = shot_probability;
    auto match = events::GenerateSyntheticMatch(so);
    if (!match) return ReportError(match.error());
    auto detected = events::DetectEventsByRules(match->tracking);
    if (!detected) return ReportError(detected.error());
    // A kick is a shot when the ground truth has one within 0.3 s of it.
    for (const auto& k : detected->kicks) {
      bool shot = false;
      for (const auto& e : match->events)
        shot |= e.type == events::EventType::kShot && std::abs(e.start_s - k.time_s) <= 0.3;
      kicks.push_back(k);
      labels.push_back(shot ? 1 : 0);
    }
  }
  events::KickTrainingSummary summary;
  auto model = events::ForestKickClassifier::Train(kicks, labels, options, &summary);
  if (!model) return ReportError(model.error());
  OrderedJson card;
  card["training_data"] =
      fmt::format("touchline synth match, seeds {}, {} min each, shot probability {}", seeds_text,
                  minutes, shot_probability);
  card["kicks"] = summary.kicks;
  card["shots"] = summary.shots;
  card["shot_class_weight"] = summary.shot_weight;
  card["trees"] = options.trees;
  card["max_depth"] = options.max_depth;
  card["train_precision"] = summary.train_precision;
  card["train_recall"] = summary.train_recall;
  card["intended_use"] =
      "shot vs other kick in `touchline events --engine hybrid`; trained on synthetic "
      "matches only, so check it on real labelled tracking before trusting it";
  if (auto s = (*model)->Save(out, card); !s) return ReportError(s.error());
  std::cout << card.dump(2) << "\n";
  return kExitOk;
}

int RunEvents(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "train") {
    return RunEventsTrain(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  std::string tracking, metadata, format, out = "events.json", csv, engine = "rules", model_path;
  bool json = false;
  events::RuleEngineOptions options;
  FlagParser parser(
      "touchline events --tracking FILE [--metadata FILE] [--format F] [--out events.json] "
      "[--csv events.csv] [--engine rules|hybrid|learned --model M] [--json]\n"
      "       touchline events train --out MODEL.yml [--engine hybrid|learned] [--seeds S,...] "
      "[--minutes M]",
      "Detects football events (passes, carries, possession changes, shots, goals, balls out, "
      "restarts) from tracking data with the rule engine (doc/events.md) and writes "
      "events.json and events.csv (doc/formats.md).");
  parser.AddString("tracking", &tracking,
                   "tracking file: EPTS raw text, Metrica CSV (home file), DFL/Sportec "
                   "positions XML, TRACAB .dat, SkillCorner v3 JSONL, PFF JSONL or tracks.csv",
                   true);
  parser.AddString("metadata", &metadata,
                   "EPTS metadata.xml (default: metadata.xml beside the tracking), the away "
                   "team's file for Metrica CSV, the DFL match information XML for sportec, "
                   "the TRACAB XML metadata for tracab, the meta data JSON for skillcorner, "
                   "the metadata JSON for pff (rosters JSON beside it)");
  parser.AddString("format", &format,
                   "metrica-epts, metrica-csv, sportec, tracab, skillcorner, pff or touchline "
                   "(default: sniffed from the file)");
  parser.AddString("out", &out, "events.json to write (default events.json)");
  parser.AddString("csv", &csv, "events.csv to write (default: beside --out)");
  parser.AddBool("json", &json, "print a JSON summary (counts per type) to stdout");
  parser.AddString("engine", &engine,
                   "rules (default), hybrid (rules plus the learned shot classifier) or "
                   "learned (the standalone learned engine)");
  std::string frames_csv;
  parser.AddString("frames-csv", &frames_csv,
                   "learned: also write each frame's features and class probabilities here");
  parser.AddString("model", &model_path,
                   "hybrid / learned: model of `touchline events train [--engine learned]`");
  parser.AddDouble("control-radius-m", &options.control_radius_m,
                   "ball within this of a player = control (default 1.5)");
  parser.AddDouble("shot-min-speed-mps", &options.shot_min_speed_mps,
                   "smoothed ball speed of a shot (default 12)");
  parser.AddDouble("shot-max-distance-m", &options.shot_max_distance_m,
                   "largest distance from the goal of a shot (default 30)");
  parser.AddDouble("goal-mouth-margin-m", &options.goal_mouth_margin_m,
                   "a shot's path crosses the goal line within the posts widened by this "
                   "(default 4)");
  parser.AddDouble("min-confidence", &options.min_confidence,
                   "drop events below this confidence (default 0)");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  std::optional<io::TrackingFormat> fmt_opt;
  if (!format.empty()) {
    auto f = io::TrackingFormatFromString(format);
    if (!f) {
      std::cerr << "error: --format: " << f.error().message << "\n";
      return kExitUsage;
    }
    fmt_opt = *f;
  }
  std::optional<fs::path> meta;
  if (!metadata.empty()) meta = metadata;
  auto data = io::ReadTrackingForEvents(tracking, meta, fmt_opt);
  if (!data) return ReportError(data.error());
  std::unique_ptr<events::ForestKickClassifier> model;
  std::unique_ptr<events::LearnedEventModel> learned;
  if (engine != "rules" && engine != "hybrid" && engine != "learned") {
    std::cerr << "error: --engine: expected rules, hybrid or learned, got '" << engine << "'\n";
    return kExitUsage;
  }
  if (engine != "rules" && model_path.empty()) {
    std::cerr << "error: --engine " << engine << " needs --model (touchline events train"
              << (engine == "learned" ? " --engine learned" : "") << ")\n";
    return kExitUsage;
  }
  if (engine == "hybrid") {
    auto loaded = events::ForestKickClassifier::Load(model_path);
    if (!loaded) return ReportError(loaded.error());
    model = std::move(*loaded);
  } else if (engine == "learned") {
    auto loaded = events::LearnedEventModel::Load(model_path);
    if (!loaded) return ReportError(loaded.error());
    learned = std::move(*loaded);
  }
  // The rules also give the state spans (ball in play, possession) and the
  // counts; the learned engine replaces their events.
  auto summary = events::DetectEventsByRules(*data, options, model.get());
  if (!summary) return ReportError(summary.error());
  if (learned) {
    const events::FrameFeatures features = events::ComputeFrameFeatures(*data);
    const auto probs = learned->Probabilities(features);
    if (!frames_csv.empty()) {
      // Per frame: the features and every class's probability (for looking
      // at what the engine saw).
      std::string text = "frame,time_s";
      for (const auto& n : events::FrameFeatureNames()) text += "," + n;
      for (int h = 0; h < events::kNumLearnedHeads; ++h)
        for (auto t : events::LearnedClasses(static_cast<events::LearnedHead>(h)))
          text += fmt::format(",p_{}", events::ToString(t));
      text += "\n";
      for (size_t r = 0; r < features.frames.size(); ++r) {
        const auto& f = data->frames[features.frames[r]];
        text += fmt::format("{},{:.3f}", f.frame, f.time_s);
        for (float v : features.rows[r]) text += fmt::format(",{:.3f}", v);
        for (int h = 0; h < events::kNumLearnedHeads; ++h)
          for (size_t c = 1; c < probs[static_cast<size_t>(h)][r].size(); ++c)
            text += fmt::format(",{:.3f}", probs[static_cast<size_t>(h)][r][c]);
        text += "\n";
      }
      if (auto s = WriteFileAtomic(frames_csv, text); !s) return ReportError(s.error());
    }
    auto ev = events::DecodeLearnedEvents(*data, features, probs, learned->decode());
    if (!ev) return ReportError(ev.error());
    summary->events = std::move(*ev);
  }
  const fs::path out_path = out;
  const fs::path csv_path = csv.empty() ? out_path.parent_path() / "events.csv" : fs::path(csv);
  if (auto s = WriteFileAtomic(out_path,
                               events::FormatEventsJson(summary->events, summary->spans, &*data));
      !s)
    return ReportError(s.error());
  if (auto s = WriteFileAtomic(csv_path, events::FormatEventsCsv(summary->events)); !s)
    return ReportError(s.error());
  std::map<std::string, int> counts;
  for (const auto& e : summary->events) ++counts[std::string(events::ToString(e.type))];
  std::cerr << fmt::format("{} frames ({} with ball), {} control segments, {} events -> {}, {}\n",
                           summary->frames, summary->frames_with_ball, summary->control_segments,
                           summary->events.size(), out_path.string(), csv_path.string());
  if (json) {
    OrderedJson j;
    j["tracking"] = tracking;
    j["frames"] = summary->frames;
    j["frames_with_ball"] = summary->frames_with_ball;
    j["control_segments"] = summary->control_segments;
    j["flicker_removed"] = summary->flicker_removed;
    j["flybys_rejected"] = summary->flybys_rejected;
    j["events"] = summary->events.size();
    j["counts"] = counts;
    j["out"] = out_path.string();
    j["csv"] = csv_path.string();
    std::cout << j.dump(2) << "\n";
  }
  return kExitOk;
}

int RunEvalEvents(const std::vector<std::string>& args) {
  std::string gt, gt_format, pred;
  double tolerance_s = 1.0;
  std::optional<double> from_s, to_s;
  bool json = false;
  FlagParser parser(
      "touchline eval events --gt FILE --gt-format metrica-json|touchline --pred events.json "
      "[--tolerance-s T] [--from-s A] [--to-s B] [--json]",
      "Scores detected events against reference events: optimal one-to-one matching of events "
      "of the same type within the tolerance; per type gt, pred, tp, precision, recall, f1 and "
      "median time error, plus micro and macro F1 (doc/events.md).");
  parser.AddString("gt", &gt, "reference events file", true);
  parser.AddString("gt-format", &gt_format,
                   "metrica-json (types are Metrica's names) or touchline (events.json)", true);
  parser.AddString("pred", &pred, "detected events (events.json)", true);
  parser.AddDouble("tolerance-s", &tolerance_s, "largest time difference of a match (default 1)");
  parser.AddOptionalDouble("from-s", &from_s, "score only events starting at or after this time");
  parser.AddOptionalDouble("to-s", &to_s, "score only events starting at or before this time");
  parser.AddBool("json", &json, "print the report as JSON");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (gt_format != "metrica-json" && gt_format != "touchline") {
    std::cerr << "error: --gt-format: expected metrica-json or touchline, got '" << gt_format
              << "'\n";
    return kExitUsage;
  }
  auto in_window = [&](double t) { return (!from_s || t >= *from_s) && (!to_s || t <= *to_s); };
  auto predicted = events::ReadEventsJson(pred);
  if (!predicted) return ReportError(predicted.error());
  std::vector<ScoredEvent> g, p;
  EventEvalOptions options;
  options.tolerance_s = tolerance_s;
  const bool metrica = gt_format == "metrica-json";
  if (metrica) {
    auto ref = events::ReadMetricaEventsJsonFile(gt);
    if (!ref) return ReportError(ref.error());
    for (const auto& e : *ref) {
      if (in_window(e.start_s)) g.push_back({e.type, e.start_s});
    }
    for (const auto& e : *predicted) {
      auto type = events::MetricaTypeOf(e);
      if (type && in_window(e.start_s)) p.push_back({*type, e.start_s});
    }
    options.types = events::MetricaScoredTypes();
  } else {
    auto ref = events::ReadEventsJson(gt);
    if (!ref) return ReportError(ref.error());
    for (const auto& e : *ref) {
      if (in_window(e.start_s)) g.push_back({std::string(events::ToString(e.type)), e.start_s});
    }
    for (const auto& e : *predicted) {
      if (in_window(e.start_s)) p.push_back({std::string(events::ToString(e.type)), e.start_s});
    }
  }
  auto report = EvaluateEvents(g, p, options);
  if (!report) return ReportError(report.error());
  if (json) {
    OrderedJson j;
    j["gt"] = gt;
    j["gt_format"] = gt_format;
    j["pred"] = pred;
    j["tolerance_s"] = tolerance_s;
    j["from_s"] = from_s ? OrderedJson(*from_s) : OrderedJson();
    j["to_s"] = to_s ? OrderedJson(*to_s) : OrderedJson();
    OrderedJson types = OrderedJson::object();
    for (const auto& [name, s] : report->types) {
      types[name] = {{"gt", s.gt},
                     {"pred", s.pred},
                     {"tp", s.tp},
                     {"precision", s.precision},
                     {"recall", s.recall},
                     {"f1", s.f1},
                     {"time_error_s", {{"median", s.median_time_error_s}}}};
    }
    j["types"] = types;
    j["micro_f1"] = report->micro_f1;
    j["macro_f1"] = report->macro_f1;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{:<14} {:>4} {:>4} {:>4} {:>6} {:>6} {:>6} {:>8}\n", "type", "gt",
                             "pred", "tp", "prec", "recall", "f1", "med_dt_s");
    for (const auto& [name, s] : report->types) {
      std::cout << fmt::format("{:<14} {:>4} {:>4} {:>4} {:>6.3f} {:>6.3f} {:>6.3f} {:>8.3f}\n",
                               name, s.gt, s.pred, s.tp, s.precision, s.recall, s.f1,
                               s.median_time_error_s);
    }
    std::cout << fmt::format("micro_f1 {:.3f}  macro_f1 {:.3f}\n", report->micro_f1,
                             report->macro_f1);
  }
  return kExitOk;
}

// tracks.csv rows of a synthetic match: players as tracks 1..22 (team A =
// home), the ball as track 0, no image boxes.
std::vector<TrackingRow> RowsOf(const events::TrackingData& d) {
  std::vector<TrackingRow> rows;
  for (const auto& f : d.frames) {
    auto row = [&](track_id_t id, Role role, std::string team, double x, double y,
                   std::optional<double> speed) {
      TrackingRow r;
      r.frame = f.frame;
      r.time_ms = f.time_s * 1000.0;
      r.track_id = id;
      r.role = role;
      r.team = std::move(team);
      r.x_m = x;
      r.y_m = y;
      r.speed_mps = speed;
      r.confidence = 1;
      rows.push_back(std::move(r));
    };
    for (const auto& p : f.players) {
      const auto& info = d.players[static_cast<size_t>(p.player)];
      row(p.player + 1,
          info.role == events::PlayerRole::kGoalkeeper ? Role::kGoalkeeper : Role::kPlayer,
          info.team == events::TeamSide::kHome ? "A" : "B", p.x_m, p.y_m, p.speed_mps);
    }
    if (f.ball) row(0, Role::kBall, "", f.ball->x_m, f.ball->y_m, std::nullopt);
  }
  return rows;
}

int RunSynthMatch(const std::vector<std::string>& args) {
  long long seed = 1;
  std::string out;
  events::SyntheticMatchOptions options;
  FlagParser parser("touchline synth match --seed S --minutes M --out DIR",
                    "Generates a seeded synthetic match: DIR/tracks.csv (players and ball in "
                    "pitch metres, doc/formats.md) and DIR/events.json (its ground-truth "
                    "events), for scoring event detectors (doc/events.md).");
  parser.AddInt64("seed", &seed, "random seed (default 1); the same seed gives the same match");
  parser.AddDouble("minutes", &options.minutes, "match clock to generate (default 5)");
  parser.AddString("out", &out, "output folder", true);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  options.seed = static_cast<std::uint64_t>(seed);
  auto match = events::GenerateSyntheticMatch(options);
  if (!match) return ReportError(match.error());
  // Ground truth names players as tracks.csv does once read back.
  std::map<std::string, std::string> id_of;
  for (size_t i = 0; i < match->tracking.players.size(); ++i)
    id_of[match->tracking.players[i].id] = fmt::format("track-{}", i + 1);
  for (auto& e : match->events) {
    if (!e.player.empty()) e.player = id_of[e.player];
    if (!e.receiver.empty()) e.receiver = id_of[e.receiver];
  }
  const fs::path dir = out;
  if (auto s = WriteTrackingCsv(dir / "tracks.csv", RowsOf(match->tracking)); !s)
    return ReportError(s.error());
  if (auto s = WriteFileAtomic(dir / "events.json",
                               events::FormatEventsJson(match->events, {}, &match->tracking));
      !s)
    return ReportError(s.error());
  std::map<std::string, int> counts;
  for (const auto& e : match->events) ++counts[std::string(events::ToString(e.type))];
  OrderedJson j;
  j["frames"] = match->tracking.frames.size();
  j["events"] = match->events.size();
  j["counts"] = counts;
  j["tracks"] = (dir / "tracks.csv").string();
  j["ground_truth"] = (dir / "events.json").string();
  std::cout << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

TL_REGISTER_SUBCOMMAND("synth", "match",
                       "seeded synthetic match: tracks.csv and its ground-truth events.json",
                       RunSynthMatch);
TL_REGISTER_COMMAND("events", "football events from tracking data (rule engine)", RunEvents);
TL_REGISTER_SUBCOMMAND("eval", "events",
                       "score detected events against reference events (per type P/R/F1)",
                       RunEvalEvents);

}  // namespace touchline::exe
