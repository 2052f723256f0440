#pragma once
// The folder a command writes its files into (--out), as one set: checked and locked before the
// work starts, so a bad --out or a second run into it fails at once; written into a fresh folder
// beside it and swapped in with one rename, so a killed, concurrent or disk-full run never
// leaves a mixed or half-written set, and no file of an earlier set stays behind.
#include "dqlcs/app/output/sha256.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::app {

/// A file to write, by a function that streams its contents (a large file need not be held in memory).
struct OutputFile {
  std::string name; ///< relative to the set's folder; may hold folders: data/curve.csv
  std::function<void(std::ostream&)> write;
};

/// What every set holds besides its files: the tool's version and the set's file names, one a
/// line. A folder that has it (or is empty, or is missing) may be replaced by dqlcs; any other
/// non-empty folder holds someone else's files and is refused.
inline constexpr const char* kManifestFile = ".dqlcs";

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

/// An OutputSet of exactly `files`, committed.
void write_output_set(const std::string& dir, const std::vector<OutputFile>& files);
void write_output_set(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

/// One file, written to a temporary name beside it and renamed (its folder created if missing).
void write_file_atomically(const std::string& path, const std::string& contents);

/// --out, checked and locked for the life of the object (an advisory lock on the folder).
class OutputDir {
public:
  /// Creates `dir` when missing (and removes it again, if still empty, when released, with the
  /// parents it made: a failed run leaves no empty folder behind). Nullopt with `error` when it is not a folder, cannot
  /// be written, holds files dqlcs did not write, or another dqlcs process holds its lock.
  static std::optional<OutputDir> open(const std::string& dir, std::string& error);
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
