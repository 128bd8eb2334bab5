// Tag store operations on both backends (bench/RESULTS.md, "Tag store on
// PostgreSQL"): one tag per transaction (a button press in the web UI), an
// import of 1,000 tags in one transaction, a field edit with the revision
// check, listing a match of 2,000 tags, and a poll that finds nothing new.
// SQLite runs in a temporary folder; PostgreSQL in the database named by
// TOUCHLINE_BENCH_PG_URI (an empty database; bench/tag_store_bench.sh starts
// a throw-away cluster and sets it).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "touchline/tagging/tag_store.h"

namespace touchline::tagging {
namespace {

std::unique_ptr<TagStore> Open(benchmark::State& state, bool postgres) {
  TagStoreOptions o;
  if (postgres) {
    const char* uri = std::getenv("TOUCHLINE_BENCH_PG_URI");
    if (!uri) {
      state.SkipWithError("set TOUCHLINE_BENCH_PG_URI (bench/tag_store_bench.sh does)");
      return nullptr;
    }
    o.path = uri;
  } else {
    auto dir = std::filesystem::temp_directory_path() /
               ("touchline_tag_store_bench_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    o.path = dir / "tags.db";
  }
  auto store = TagStore::Create(o);
  if (!store) {
    state.SkipWithError(store.error().ToString().c_str());
    return nullptr;
  }
  return std::move(*store);
}

Tag MakeTag(match_id_t m, analyst_id_t a, double t) {
  Tag tag;
  tag.match_id = m;
  tag.analyst_id = a;
  tag.start_ms = t;
  tag.end_ms = t + 1000;
  tag.code = "attacking.pass.short";
  tag.qualifiers = {{"outcome", "complete"}};
  tag.players = {"H7", "H9"};
  tag.team = "A";
  return tag;
}

struct Fixture {
  std::unique_ptr<TagStore> store;
  match_id_t match = kInvalidMatchId;
  analyst_id_t analyst = kInvalidAnalystId;
};

Fixture Setup(benchmark::State& state, const std::string& name) {
  Fixture f;
  f.store = Open(state, state.range(0) == 1);
  if (!f.store) return f;
  static int counter = 0;
  auto m = f.store->AddMatch(
      {.name = name + std::to_string(getpid()) + "_" + std::to_string(++counter)});
  auto a = f.store->GetOrAddAnalyst("bench");
  if (!m || !a) {
    state.SkipWithError("cannot add the match");
    f.store.reset();
    return f;
  }
  f.match = m->id;
  f.analyst = a->id;
  return f;
}

void BM_AddTag(benchmark::State& state) {
  Fixture f = Setup(state, "add");
  if (!f.store) return;
  double t = 0;
  for (auto _ : state) {
    auto r = f.store->AddTag(MakeTag(f.match, f.analyst, t += 40));
    if (!r) state.SkipWithError(r.error().ToString().c_str());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Import1000(benchmark::State& state) {
  Fixture f = Setup(state, "import");
  if (!f.store) return;
  std::vector<Tag> batch;
  for (int i = 0; i < 1000; ++i) batch.push_back(MakeTag(f.match, f.analyst, i * 40.0));
  for (auto _ : state) {
    auto r = f.store->AddTags(batch);
    if (!r) state.SkipWithError(r.error().ToString().c_str());
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}

void BM_EditWithRevisionCheck(benchmark::State& state) {
  Fixture f = Setup(state, "edit");
  if (!f.store) return;
  auto tag = f.store->AddTag(MakeTag(f.match, f.analyst, 0));
  if (!tag) return state.SkipWithError("cannot add");
  Tag t = *tag;
  int i = 0;
  for (auto _ : state) {
    t.notes = std::to_string(++i);
    auto r = f.store->UpdateTagIfRevision(t, t.revision, f.analyst);
    if (!r) {
      state.SkipWithError(r.error().ToString().c_str());
      break;
    }
    t = *r;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ListMatch2000(benchmark::State& state) {
  Fixture f = Setup(state, "list");
  if (!f.store) return;
  std::vector<Tag> batch;
  for (int i = 0; i < 2000; ++i) batch.push_back(MakeTag(f.match, f.analyst, i * 40.0));
  if (!f.store->AddTags(batch)) return state.SkipWithError("cannot import");
  for (auto _ : state) {
    auto r = f.store->ListTags({.match_id = f.match});
    if (!r || r->size() != 2000) state.SkipWithError("list failed");
  }
  state.SetItemsProcessed(state.iterations() * 2000);
}

void BM_PollNothingNew(benchmark::State& state) {
  Fixture f = Setup(state, "poll");
  if (!f.store) return;
  std::vector<Tag> batch;
  for (int i = 0; i < 2000; ++i) batch.push_back(MakeTag(f.match, f.analyst, i * 40.0));
  if (!f.store->AddTags(batch)) return state.SkipWithError("cannot import");
  auto rev = f.store->CurrentRevision();
  for (auto _ : state) {
    auto r = f.store->ChangesSince(*rev, f.match);
    if (!r || !r->changed.empty()) state.SkipWithError("poll failed");
  }
  state.SetItemsProcessed(state.iterations());
}

// Argument 0: SQLite, 1: PostgreSQL.
BENCHMARK(BM_AddTag)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Import1000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EditWithRevisionCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ListMatch2000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PollNothingNew)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace touchline::tagging

BENCHMARK_MAIN();
