#pragma once
// Checkpoints of a long run (`dqlcs run --checkpoint-every N`, `dqlcs run --resume DIR`): between
// two trials a run carries only its random streams' states, its rule bases, its trial counter
// (which fixes the session) and the outputs it has written so far. A checkpoint saves the first
// three, and how far each output file reached (its size and hash: the files themselves are
// beside it, checkpoint-trials.csv and so on), with the run's arguments and the hashes of the
// files it read, so that a resumed run writes byte-identical files to one that was never
// interrupted, and a checkpoint costs the same at trial 100 as at trial 100,000.
//
// Format "dqlcs-checkpoint 2": a text file of records, one a line, each a keyword and its fields
// separated by single spaces. A string is written as its length, a colon and its bytes
// ("5:hello"), so it may hold spaces and newlines; a double as the 16 hex digits of its bits, so
// it comes back exact. The last line, "end <sha256>", hashes everything before it: a truncated or
// edited checkpoint is refused, not half-read.
#include "dqlcs/app/figures/robot_path.hpp"
#include "dqlcs/app/output/output_dir.hpp"

#include "dqlcs/core/experiment.hpp"
#include "dqlcs/core/rng.hpp"
#include "dqlcs/devices/estop_monitor.hpp"
#include "dqlcs/devices/trace.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// The arguments of `dqlcs run`, as given on its command line.
struct RunArgs {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint32_t> trials;
  std::string out;
  bool trajectory = false;
  bool path = false;
  std::string path_trials;
  bool expert = false;
  bool quiet = false; ///< not kept by a checkpoint: the resuming command line says
  std::string save_rules;
  std::string load_rules;
  std::vector<std::string> sets;
  std::uint32_t checkpoint_every = 0; ///< trials between checkpoints; 0: none
  std::string resume;                 ///< --resume DIR; not kept by a checkpoint
  std::string command;                ///< recorded in summary.json
};

/// A file a run writes as it goes, as far as a checkpoint counts it.
struct FileMark {
  std::string name; ///< in the output set: trials.csv, trajectory.csv, path.csv
  std::uint64_t bytes = 0;
  std::string sha256; ///< of those bytes
};

/// All a run carries from one trial to the next, taken after trial `done`. What grows with the
/// run is in the files it writes as it goes (RunSettings::stream_dir), of which the state holds
/// only how far they reached: its size does not grow with the trials.
struct RunState {
  std::uint32_t done = 0;                                        ///< trials run so far
  std::vector<std::pair<std::string, RngStream::State>> streams; ///< the world's, then the agent's
  std::string rules;                                             ///< every module's rule base (dqlcs-rules text)
  devices::LinkCounters counters;                                ///< summed over the trials
  std::vector<FileMark> files;  ///< trials.csv, then trajectory.csv and path.csv if recorded
  std::vector<PathPoint> drawn; ///< the points so far of the trials path.svg draws
};

struct Checkpoint {
  std::string tool; ///< the version that wrote it; only the same version resumes it
  std::string cwd;  ///< the absolute working directory the run was started in
  RunArgs args;
  std::string scenario_sha256;
  std::vector<std::pair<std::string, std::string>> includes; ///< include_hashes
  std::string load_rules_sha256;                             ///< empty without --load-rules
  RunState state;
};

std::string checkpoint_text(const Checkpoint& c);

/// Reads a checkpoint; nullopt with `error` set when it is not one, or is damaged.
std::optional<Checkpoint> parse_checkpoint(std::string_view text, std::string& error);

} // namespace dqlcs::app
