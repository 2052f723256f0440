#pragma once
// The folder a command writes its files into (--out), as one set: checked and locked before the
// work starts, so a bad --out or a second run into it fails at once; written into a fresh folder
// beside it and swapped in with one rename, so a killed, concurrent or disk-full run never
// leaves a mixed or half-written set, and no file of an earlier set stays behind.
#include "dqlcs/app/output/sha256.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// A file to write, by a function that streams its contents (a large file need not be held in memory).
struct OutputFile {
  std::string name; ///< relative to the set's folder; may hold folders: data/curve.csv
  std::function<void(std::ostream&)> write;
};

/// What every set holds besides its files: the tool's version and the set's file names, one a
/// line. A folder may be replaced by dqlcs when it is missing, empty, or holds this manifest and
/// no file it does not list (besides a checkpoint's files); any other folder is refused, so that
/// no file of a user's is ever deleted.
inline constexpr const char* kManifestFile = ".dqlcs";
/// A checkpointed run's state, inside its --out folder (it and the run's `checkpoint-*` files
/// are dqlcs's own, though not yet of the set).
inline constexpr const char* kCheckpointFile = "checkpoint.dqlcs";
/// A sweep shard's manifest, in its folder: such a folder holds finished runs, and is never
/// replaced by a set.
inline constexpr const char* kShardManifestFile = "shard.dqlcs";

/// A new set of files for the folder `dir`, being written. It is staged in
/// `.<name>.dqlcs-new-<pid>` beside `dir`; commit() puts it in `dir`'s place with one rename (an
/// atomic exchange when `dir` exists, whose old contents are then removed), so `dir` holds either
/// its old set or the whole new one. SIGINT, SIGTERM and SIGHUP wait until the swap is done. A
/// failure throws with its reason ("No space left on device") and leaves `dir` as it was; a set
/// never committed is removed, and so are the leftovers of writers that were killed.
class OutputSet {
public:
  explicit OutputSet(const std::string& dir);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  /// Where the set is being written: a caller may put folders of its own there too (runs/).
  [[nodiscard]] const std::string& staging() const { return staging_; }
  void write(const std::vector<OutputFile>& files) const;
  void write(const std::vector<std::pair<std::string, std::string>>& files) const;
  /// Puts the file at `path` in the set as `name` (a hard link: the file is not copied, and stays
  /// where it is; a copy when the two are on different file systems).
  void adopt(const std::string& path, const std::string& name) const;
  /// Adds the manifest (every file of the staging folder) and swaps the set in.
  void commit();

private:
  std::string dir_, staging_;
  bool committed_ = false;
};

/// The rows of an output that grows with a run (trials.csv, trajectory.csv, path.csv), as they
/// are made: held in memory, or appended to a file so that memory does not grow with the run.
/// Either way the SHA-256 of the bytes so far is kept, for a checkpoint to name them.
class RowStream {
public:
  RowStream() = default; ///< in memory
  /// A new, empty file at `path` (one already there is replaced).
  static RowStream create(const std::string& path);
  /// The file at `path` cut back to its first `bytes`, which must hash to `sha256` (a
  /// checkpoint's mark), to be continued; each of those bytes' lines is handed to `line`
  /// without its newline. Throws with the reason when the file is shorter or its bytes differ.
  static RowStream resume(const std::string& path, std::uint64_t bytes, const std::string& sha256,
                          const std::function<void(std::string_view)>& line = {});
  RowStream(RowStream&& o) noexcept;
  RowStream& operator=(RowStream&& o) noexcept;
  RowStream(const RowStream&) = delete;
  RowStream& operator=(const RowStream&) = delete;
  ~RowStream();

  void append(std::string_view rows);
  /// Everything appended is on the disk (written and fsync'ed): a checkpoint may count it.
  void sync();
  /// Writes what is buffered and closes the file; throws with the reason ("No space left on device").
  void close();
  [[nodiscard]] std::uint64_t bytes() const { return bytes_; }
  [[nodiscard]] std::string sha256() const { return sha_.hex(); }
  [[nodiscard]] bool in_memory() const { return path_.empty(); }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// In memory: every row; in a file: what is not yet written.
  [[nodiscard]] const std::string& text() const { return buffer_; }

private:
  void write_buffer();
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t bytes_ = 0;
  Sha256 sha_;
};

/// `path` absolute, with every symbolic link of the part that exists resolved and the rest as it
/// is (std::filesystem::weakly_canonical, without its failure on a missing path).
std::filesystem::path real_path(const std::filesystem::path& p, std::error_code& ec);
std::string real_path(const std::string& path);

/// The folder `text` names, as dqlcs writes a set there: absolute, with `.`, `..` and a trailing
/// slash resolved, and symbolic links followed (a set goes where a link points; the link stays).
/// Nullopt with `error` when no set can stand there: an empty name or one with a control
/// character, a link to nothing, the root, the current folder or one that holds it (the shell
/// would be left in a folder that is gone), a name longer than 255 bytes.
std::optional<std::string> resolve_out_folder(const std::string& text, std::string& error);

/// Why a file option (--save-rules, --plot, --trace) cannot be written at `path`, nullopt when it
/// can: checked before the work starts, so that the work is not lost to a name. A file there is
/// replaced; missing folders on the way are created when it is written.
std::optional<std::string> output_file_problem(const std::string& path);

/// An OutputSet of exactly `files`, committed.
void write_output_set(const std::string& dir, const std::vector<OutputFile>& files);
void write_output_set(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

/// One file, written to a temporary name beside it and renamed (its folder created if missing).
void write_file_atomically(const std::string& path, const std::string& contents);

/// A file a user named (--save-rules, --plot, --trace), written as write_file_atomically does; in
/// a set's folder, or a folder made for it, it joins that set's manifest, so that the next set
/// written there replaces it rather than refusing the folder. Not for files written beside one
/// another by threads (a shard's runs): the manifest is rewritten.
void write_output_file(const std::string& path, const std::string& contents);

/// --out, checked and locked for the life of the object (an advisory lock on the folder).
class OutputDir {
public:
  /// What the folder is for: a set replaced as a whole, or a sweep shard's runs, added to.
  enum class Use { set, shard };
  /// Creates `dir` when missing (and removes it again, if still empty, when released, with the
  /// parents it made: a failed run leaves no empty folder behind). Nullopt with `error` when no
  /// set can stand there (resolve_out_folder), it is not a folder, cannot be written, holds a file
  /// that is not of a set dqlcs wrote there, holds a shard's runs (unless for the shard), or
  /// another dqlcs process holds its lock. path() is the folder resolved. `argument` names the
  /// folder in the messages as the caller took it ("--out", or Python's "out").
  static std::optional<OutputDir> open(const std::string& dir, std::string& error, Use use = Use::set,
                                       std::string_view argument = "--out");
  OutputDir(OutputDir&& o) noexcept
      : dir_(std::move(o.dir_)), fd_(std::exchange(o.fd_, -1)), created_(std::exchange(o.created_, {})) {}
  OutputDir& operator=(OutputDir&& o) noexcept;
  OutputDir(const OutputDir&) = delete;
  ~OutputDir();
  [[nodiscard]] const std::string& path() const { return dir_; }
  void replace(const std::vector<OutputFile>& files) const { write_output_set(dir_, files); }
  void replace(const std::vector<std::pair<std::string, std::string>>& files) const { write_output_set(dir_, files); }

private:
  OutputDir(std::string dir, int fd, std::string created)
      : dir_(std::move(dir)), fd_(fd), created_(std::move(created)) {}
  void release();
  std::string dir_;
  int fd_ = -1;
  std::string created_; ///< the topmost folder of dir_'s path this object made (empty: none)
};

} // namespace dqlcs::app
