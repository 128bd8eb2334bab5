#include "touchline/pipeline/online_pass.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "touchline/pipeline/internal/bounded_queue.h"
#include "touchline/util/log.h"

namespace touchline {

Status OnlinePassOptions::Validate() const {
  if (queue_frames < 1) return InvalidArgument("analyze: queue_frames must be >= 1");
  return OkStatus();
}

void LatencyHistogram::Add(double ms) {
  const int bin = std::clamp(static_cast<int>(ms / kBinMs), 0, kBins - 1);
  ++bins_[bin];
  ++count_;
}

std::optional<double> LatencyHistogram::Percentile(double q) const {
  if (count_ == 0) return std::nullopt;
  const long long rank = static_cast<long long>(std::ceil(q * count_));
  long long seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max(1LL, rank)) return (i + 0.5) * kBinMs;
  }
  return (kBins - 0.5) * kBinMs;
}

namespace {

using Queue = internal::BoundedQueue<FrameWork>;

class Clock {
 public:
  explicit Clock(std::map<std::string, double>* totals) : totals_(totals) {}
  // ms, when given, receives this call's time.
  Status Time(Stage& stage, FrameWork& work, double* ms = nullptr) {
    const double t = MonotonicSeconds();
    Status s = stage.Process(work);
    const double elapsed_ms = 1000.0 * (MonotonicSeconds() - t);
    (*totals_)[std::string(stage.Name())] += elapsed_ms;
    if (ms) *ms = elapsed_ms;
    return s;
  }
  void Add(const std::string& name, double since_s) {
    (*totals_)[name] += 1000.0 * (MonotonicSeconds() - since_s);
  }

 private:
  std::map<std::string, double>* totals_;
};

// The first error of any thread.
class FirstError {
 public:
  void Set(const Status& s) {
    std::lock_guard lock(mutex_);
    if (s || status_) return;  // Only the first error.
    status_ = s;
  }
  Status Get() {
    std::lock_guard lock(mutex_);
    return status_ ? *status_ : OkStatus();
  }

 private:
  std::mutex mutex_;
  std::optional<Status> status_;
};

// Decode one frame, find cuts, plan detection. nullopt at the end.
Result<std::optional<FrameWork>> Produce(const OnlineStages& st, Clock& clock) {
  // Decode time without the wait for a live file's frames.
  const double t = MonotonicSeconds() - st.decode->waited_s();
  double arrival = 0;
  TL_ASSIGN_OR_RETURN(auto frame, st.decode->Next(&arrival));
  clock.Add("decode", t + st.decode->waited_s());
  if (!frame) return std::optional<FrameWork>();
  FrameWork work;
  work.frame = std::move(*frame);
  work.arrival_s = arrival;
  return std::optional<FrameWork>(std::move(work));
}

Status Prepare(const OnlineStages& st, Clock& clock, FrameWork& work) {
  TL_RETURN_IF_ERROR(clock.Time(*st.cut, work));
  st.policy->PlanDetection(&work);
  return OkStatus();
}

}  // namespace

Status SkipOnlinePass(const OnlineStages& st, long long frames) {
  std::map<std::string, double> ms;
  Clock clock(&ms);
  Progress progress("resume: skip", frames);
  for (long long i = 0; i < frames; ++i) {
    TL_ASSIGN_OR_RETURN(auto work, Produce(st, clock));
    if (!work) {
      return FailedPrecondition(fmt::format(
          "cannot resume: the video ended after {} frames, before the checkpoint's frame {}", i,
          frames));
    }
    TL_RETURN_IF_ERROR(Prepare(st, clock, *work));
    TL_RETURN_IF_ERROR(st.detect->Skip(*work));
    progress.Update(i + 1);
  }
  progress.Finish();
  return OkStatus();
}

Status RunOnlinePass(const OnlineStages& st, const OnlinePassOptions& options, const StopFlag* stop,
                     RunOutcome* outcome, OnlinePassReport* report) {
  TL_RETURN_IF_ERROR(options.Validate());
  const bool live = st.decode->live();
  st.detect->SkipDroppedFrames(live);
  const long long total = st.decode->Info().frame_count;
  Progress progress("analyze", total);
  std::map<std::string, double> decode_ms, detect_ms, main_ms;
  Clock main_clock(&main_ms);

  // The main thread's part: every stage after detection.
  auto finish = [&](FrameWork& work) -> Status {
    if (report->frames == 0) report->first_ms = work.frame.time_ms;
    if (report->frames > 0) report->last_step_ms = work.frame.time_ms - report->last_ms;
    report->last_ms = work.frame.time_ms;
    st.policy->PlanCalibration(&work);
    const double main_start_s = MonotonicSeconds();
    std::string_view slowest;
    double slowest_ms = 0;
    for (Stage* s : st.stages) {
      if (work.cut) s->OnCut();
      double ms = 0;
      TL_RETURN_IF_ERROR(main_clock.Time(*s, work, &ms));
      if (ms > slowest_ms) {
        slowest_ms = ms;
        slowest = s->Name();
      }
    }
    st.policy->ObserveCalibration(work);
    const double latency_ms = 1000.0 * (MonotonicSeconds() - work.arrival_s);
    report->latency.Add(latency_ms);
    if (latency_ms > 100) {
      // Where a slow frame's time went (--verbose): waiting before the main
      // thread (decode, detection, queues) or in one of its stages.
      LogDebug(
          "frame {}: latency {:.0f} ms, {:.0f} ms before the main thread's stages, slowest {} "
          "{:.0f} ms",
          work.frame.index, latency_ms, 1000.0 * (main_start_s - work.arrival_s), slowest,
          slowest_ms);
    }
    for (Stage* s : st.after) TL_RETURN_IF_ERROR(main_clock.Time(*s, work));
    if (st.on_frame) st.on_frame(work);
    ++report->frames;
    progress.Update(report->frames);
    if (st.after_frame) TL_RETURN_IF_ERROR(st.after_frame(work, *report));
    return OkStatus();
  };

  Status result = OkStatus();
  if (!options.threads) {
    Clock decode_clock(&decode_ms), detect_clock(&detect_ms);
    while (true) {
      if (CheckStop(stop, "analysis", report->frames, outcome)) break;
      auto next = Produce(st, decode_clock);
      if (!next) {
        result = Status(std::unexpected(next.error()));
        break;
      }
      if (!*next) break;
      FrameWork& work = **next;
      if (!live) work.arrival_s = MonotonicSeconds();
      if (result = Prepare(st, decode_clock, work); !result) break;
      if (result = detect_clock.Time(*st.detect, work); !result) break;
      if (result = finish(work); !result) break;
    }
  } else {
    const size_t capacity = static_cast<size_t>(live ? 1 : options.queue_frames);
    Queue decoded(capacity), detected(capacity);
    FirstError errors;
    std::atomic<long long> dropped{0};
    std::thread decode_thread([&] {
      Clock clock(&decode_ms);
      while (true) {
        auto next = Produce(st, clock);
        if (!next) {
          errors.Set(std::unexpected(next.error()));
          break;
        }
        if (!*next) break;
        FrameWork& work = **next;
        if (live) {
          // Behind: the frame is gone, as on a live feed. Cut detection
          // and the plan see only the frames that are processed.
          if (decoded.size() >= capacity) {
            ++dropped;
            continue;
          }
        }
        if (auto s = Prepare(st, clock, work); !s) {
          errors.Set(s);
          break;
        }
        if (!decoded.Push(std::move(work))) break;
      }
      decoded.Close();
    });
    std::thread detect_thread([&] {
      Clock clock(&detect_ms);
      while (auto work = decoded.Pop()) {
        if (!live) work->arrival_s = MonotonicSeconds();
        if (auto s = clock.Time(*st.detect, *work); !s) {
          errors.Set(s);
          break;
        }
        if (!detected.Push(std::move(*work))) break;
      }
      detected.Close();
      decoded.Close();
    });
    while (true) {
      if (CheckStop(stop, "analysis", report->frames, outcome)) break;
      auto work = detected.Pop();
      if (!work) break;
      if (result = finish(*work); !result) break;
    }
    decoded.Close();
    detected.Close();
    decode_thread.join();
    detect_thread.join();
    report->dropped_frames = dropped.load();
    if (result) result = errors.Get();
  }
  progress.Finish();
  report->decode = st.decode->Report();
  for (const auto* m : {&decode_ms, &detect_ms, &main_ms}) {
    for (const auto& [k, v] : *m) report->stage_ms[k] += v;
  }
  return result;
}

}  // namespace touchline
