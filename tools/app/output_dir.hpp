#pragma once
// The folder a command writes its files into (--out), as one set: checked and locked before the
// work starts, so a bad --out or a second run into it fails at once; written into a fresh folder
// beside it and swapped in with one rename, so a killed, concurrent or disk-full run never
// leaves a mixed or half-written set, and no file of an earlier set stays behind.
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
  /// Adds the manifest (every file of the staging folder) and swaps the set in.
  void commit();

private:
  std::string dir_, staging_;
  bool committed_ = false;
};

/// An OutputSet of exactly `files`, committed.
void write_output_set(const std::string& dir, const std::vector<OutputFile>& files);
void write_output_set(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

/// One file, written to a temporary name beside it and renamed (its folder created if missing).
void write_file_atomically(const std::string& path, const std::string& contents);

/// --out, checked and locked for the life of the object (an advisory lock on the folder).
class OutputDir {
public:
  /// Creates `dir` when missing (and removes it again, if still empty, when released: a failed
  /// run leaves no empty folder behind). Nullopt with `error` when it is not a folder, cannot be written,
  /// holds files dqlcs did not write, or another dqlcs process holds its lock.
  static std::optional<OutputDir> open(const std::string& dir, std::string& error);
  OutputDir(OutputDir&& o) noexcept
      : dir_(std::move(o.dir_)), fd_(std::exchange(o.fd_, -1)), created_(std::exchange(o.created_, false)) {}
  OutputDir& operator=(OutputDir&& o) noexcept;
  OutputDir(const OutputDir&) = delete;
  ~OutputDir();
  [[nodiscard]] const std::string& path() const { return dir_; }
  void replace(const std::vector<OutputFile>& files) const { write_output_set(dir_, files); }
  void replace(const std::vector<std::pair<std::string, std::string>>& files) const { write_output_set(dir_, files); }

private:
  OutputDir(std::string dir, int fd, bool created) : dir_(std::move(dir)), fd_(fd), created_(created) {}
  void release();
  std::string dir_;
  int fd_ = -1;
  bool created_ = false; ///< this object made the folder
};

} // namespace dqlcs::app
