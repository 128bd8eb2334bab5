// Checkpoints of a long `analyze` run (doc/formats.md, "checkpoint"): every
// --checkpoint-every seconds of video the post-match pass one writes, next
// to its row files, one file that holds how far it got (frames, the lengths
// of frames.csv and tracks_pass1.csv at that point), fingerprints of what
// the run read (video, model, detections, calibration, config) and of the
// options that shape its rows, and the state of every stage after that
// frame (math/state_io.h). `analyze --resume` reads it, refuses it naming
// what differs, or cuts the row files back to the checkpoint and continues,
// giving the rows an uninterrupted run gives.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

// File name of the checkpoint in the staging folder (and in the output
// folder of a run that ended failed or interrupted).
inline constexpr std::string_view kCheckpointFile = "checkpoint.bin";
inline constexpr int kCheckpointFormat = 1;

struct Checkpoint {
  OrderedJson manifest;  // The second line of the file (doc/formats.md).
  std::string state;     // The stages' state (math/state_io.h).
};

// Writes the checkpoint atomically and durably: a temporary file beside it,
// fsync, rename over the old one, fsync of the folder. A crash at any point
// leaves the old checkpoint or the new one, whole.
Status WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// Reads and checks a checkpoint (magic line, format, the state's size and
// hash); errors name the file and what is wrong.
Result<Checkpoint> ReadCheckpoint(const std::filesystem::path& path);

// Fingerprint of an input: its path and, for a file, its size and a hash
// of its first and last 4 MiB (a folder: the names and sizes of its files);
// a stream URL: the URL alone.
OrderedJson InputFingerprint(const std::string& path);

// The identity of the running build (version, and the size and time of
// the executable): a checkpoint's state is read back by the same build only.
std::string BuildIdentity();

// The keys of `saved` and `now` (flat objects) whose values differ, one
// line each: "KEY: checkpoint VALUE, now VALUE".
std::vector<std::string> Differences(const OrderedJson& saved, const OrderedJson& now);

// FNV-1a, 64 bits, as 16 hex digits.
std::string Fnv1a64Hex(std::string_view bytes);

}  // namespace touchline
