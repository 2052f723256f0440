#include "dqlcs/app/output/output_dir.hpp"

#include "dqlcs/app/version.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <unistd.h>

namespace dqlcs::app {
namespace {

namespace fs = std::filesystem;

std::string reason() { return std::strerror(errno); }

/// Blocks the signals that end a run while the set is swapped in, and delivers them after.
class HoldSignals {
public:
  HoldSignals() {
    sigset_t s;
    sigemptyset(&s);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&s, sig);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~HoldSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  HoldSignals(const HoldSignals&) = delete;
  HoldSignals& operator=(const HoldSignals&) = delete;

private:
  sigset_t old_{};
};

/// The longest name a folder entry may have, in bytes (NAME_MAX of Linux's file systems).
constexpr std::size_t kMaxName = 255;

/// `head` + `tail`, with room for `room` more bytes within kMaxName: a head too long for it is cut
/// and the first 16 hex digits of its SHA-256 added, so that two long heads still differ.
std::string fitted_name(const std::string& head, std::string_view tail, std::size_t room) {
  if (head.size() + tail.size() + room <= kMaxName) return head + std::string(tail);
  const std::string hash = "~" + sha256_hex(head).substr(0, 16);
  return head.substr(0, kMaxName - room - tail.size() - hash.size()) + hash + std::string(tail);
}

constexpr std::size_t kPidRoom = 10; ///< the digits of a pid appended to a staging name

/// `.<name>.dqlcs-new-` beside `dir`: the prefix of its sets being written.
fs::path staging_prefix(const fs::path& dir) {
  return dir.parent_path() / fitted_name("." + dir.filename().string(), ".dqlcs-new-", kPidRoom);
}

/// Removes the staging folders of writers that no longer run (killed with SIGKILL, say).
void remove_leftovers(const fs::path& dir) {
  const fs::path prefix = staging_prefix(dir);
  const fs::path parent = prefix.parent_path().empty() ? fs::path(".") : prefix.parent_path();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    const std::string want = prefix.filename().string();
    if (name.rfind(want, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + want.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

void write_one(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), reason()));
  errno = 0;
  write(out);
  out.flush();
  if (!out)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), errno ? reason() : "write failed"));
  out.close();
  if (!out)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), errno ? reason() : "write failed"));
}

/// A manifest of the files `names` (sorted).
std::string manifest_text(const std::vector<std::string>& names) {
  std::string text = fmt::format("# {} output set: these files, written together\n", kToolVersion);
  for (const auto& n : names) text += n + '\n';
  return text;
}

/// The file names a set's manifest lists (empty when `dir` has none).
std::set<std::string> manifest_names(const fs::path& dir) {
  std::set<std::string> names;
  std::ifstream in(dir / kManifestFile);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') names.insert(line);
  return names;
}

/// Files dqlcs puts into a set's folder itself, besides the set: a checkpointed run's growing
/// files, and the temporary name of a file being written (write_file_atomically).
bool own_working_file(const std::string& relative) {
  return relative == kCheckpointFile || relative.rfind("checkpoint-", 0) == 0 ||
      relative.find(".dqlcs-tmp-") != std::string::npos;
}

/// Up to five names of `names`, and how many more: "a, b (and 3 more)".
std::string some_of(const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < 5; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 5) list += fmt::format(" (and {} more)", names.size() - 5);
  return list;
}

/// Why dqlcs may not replace `dir` as a whole, "" when it may: it is missing, empty, or a set by
/// its manifest that holds no file but the set's own (and dqlcs's working files).
std::string why_not_replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec) || fs::is_empty(dir, ec)) return "";
  if (fs::exists(dir / kShardManifestFile, ec))
    return fmt::format("it holds a sweep shard's runs ({}), which a new set would delete; merge them with "
                       "dqlcs merge, or give another folder",
                       kShardManifestFile);
  const bool ours = fs::exists(dir / kManifestFile, ec);
  const auto listed = manifest_names(dir);
  std::vector<std::string> foreign;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), dir, ec).generic_string();
    if (it->is_directory(ec) && !it->is_symlink(ec)) continue; // a folder is judged by what it holds
    if (rel == kManifestFile || listed.count(rel) != 0 || own_working_file(rel)) continue;
    foreign.push_back(rel);
  }
  if (ec) return fmt::format("cannot read what it holds: {}", ec.message());
  if (foreign.empty()) return "";
  std::sort(foreign.begin(), foreign.end());
  if (!ours)
    return fmt::format("it holds files dqlcs did not write (no {} manifest in it): {}; give a new or empty folder, "
                       "since a run replaces its folder as a whole",
                       kManifestFile, some_of(foreign));
  return fmt::format("it holds files that are not of the set dqlcs wrote there (not in its {} manifest): {}; "
                     "move them out, or give another folder, since a run replaces its folder as a whole",
                     kManifestFile, some_of(foreign));
}

/// Whether `text` holds a byte below 0x20 or DEL: a name no one means, and no terminal shows.
bool has_control_character(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == '\x7f'; });
}

} // namespace

fs::path real_path(const fs::path& p, std::error_code& ec) {
  fs::path head = p, tail;
  while (!fs::exists(head, ec) && head.has_relative_path()) {
    tail = tail.empty() ? head.filename() : head.filename() / tail;
    head = head.parent_path();
  }
  if (ec) return {};
  const fs::path real = fs::canonical(head, ec);
  return tail.empty() ? real : (real / tail).lexically_normal();
}

std::string real_path(const std::string& path) {
  std::error_code ec;
  const fs::path p = real_path(fs::absolute(path, ec).lexically_normal(), ec);
  return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

std::optional<std::string> resolve_out_folder(const std::string& text, std::string& error) {
  if (text.empty()) {
    error = "give a folder's name";
    return std::nullopt;
  }
  if (has_control_character(text)) {
    error = "the name holds a control character (a tab, a newline, ...), which no one means in a folder's name";
    return std::nullopt;
  }
  std::error_code ec;
  fs::path p = fs::absolute(text, ec).lexically_normal();
  if (!ec && p.filename().empty() && p.has_relative_path()) p = p.parent_path(); // "fresh/" is "fresh"
  std::error_code missing; // a folder that is not there yet is no error
  if (!ec && fs::is_symlink(fs::symlink_status(p, missing)) && !fs::exists(p, missing)) {
    error = fmt::format("it is a symbolic link to {}, which does not exist; create that folder, or give another",
                        fs::read_symlink(p, missing).string());
    return std::nullopt;
  }
  if (!ec) p = real_path(p, ec); // links followed: the set goes where a link points, the link stays
  if (ec) {
    error = fmt::format("cannot resolve it: {}", ec.message());
    return std::nullopt;
  }
  if (p.filename().empty() && p.has_relative_path()) p = p.parent_path();
  const fs::path cwd = fs::current_path(ec);
  if (!p.has_relative_path()) {
    error = "it is the root folder; give a folder of its own";
    return std::nullopt;
  }
  const fs::path from_out = ec ? fs::path("..") : fs::relative(cwd, p, ec);
  if (!ec && (from_out.empty() || *from_out.begin() != "..")) {
    error = fmt::format("it is the current folder, or holds it ({}): a run replaces its folder as a whole, which "
                        "would pull the folder out from under the shell; give a folder inside it, e.g. --out ./out",
                        p.string());
    return std::nullopt;
  }
  if (p.filename().string().size() > kMaxName) {
    error =
        fmt::format("its name is {} bytes, too long for a folder (at most {})", p.filename().string().size(), kMaxName);
    return std::nullopt;
  }
  return p.string();
}

std::optional<std::string> output_file_problem(const std::string& path) {
  if (path.empty()) return "give a file's name";
  if (has_control_character(path))
    return "the name holds a control character (a tab, a newline, ...), which no one means in a file's name";
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec).lexically_normal();
  if (ec || p.filename().empty()) return "it names a folder; give a file's name";
  if (p.filename().string().size() > kMaxName)
    return fmt::format("its name is {} bytes, too long for a file (at most {})", p.filename().string().size(),
                       kMaxName);
  if (fs::exists(p, ec)) {
    if (fs::is_directory(p, ec)) return "it is a folder; give a file's name";
    if (!fs::is_regular_file(p, ec)) return "it is not a regular file (a device, a pipe, ...)";
  }
  // The nearest folder that is there must be a folder one may write into: the file is written
  // beside its name and renamed, and any folders missing on the way are created.
  fs::path at = p.parent_path();
  while (!fs::exists(at, ec) && at.has_relative_path()) at = at.parent_path();
  if (!fs::is_directory(at, ec)) return fmt::format("{} is a file, so no folder can be made under it", at.string());
  if (::access(at.c_str(), W_OK) != 0) return fmt::format("cannot write into {}: {}", at.string(), reason());
  // access() answers by the permission bits, which /proc and /sys grant root and then refuse:
  // where the file's own folder is there, a file is made in it and removed, so that the run
  // fails now and not after its work.
  if (at == p.parent_path()) {
    const fs::path probe = at / fmt::format(".{}.dqlcs-probe-{}", p.filename().string().substr(0, 64), ::getpid());
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) return fmt::format("cannot create a file in {}: {}", at.string(), reason());
    ::close(fd);
    ::unlink(probe.c_str());
  }
  return std::nullopt;
}

OutputSet::OutputSet(const std::string& dir_text) {
  std::string error;
  const auto resolved = resolve_out_folder(dir_text, error);
  if (!resolved) throw std::runtime_error(fmt::format("{}: {}", dir_text, error));
  dir_ = *resolved;
  const fs::path dir(dir_);
  if (const std::string why = why_not_replaceable(dir); !why.empty())
    throw std::runtime_error(fmt::format("{}: {}", dir_text, why));
  if (dir.has_parent_path()) fs::create_directories(dir.parent_path());
  remove_leftovers(dir);
  staging_ = staging_prefix(dir).string() + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_);
}

OutputSet::~OutputSet() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void OutputSet::write(const std::vector<OutputFile>& files) const {
  for (const auto& f : files) {
    const fs::path p = fs::path(staging_) / f.name;
    fs::create_directories(p.parent_path());
    write_one(p, f.write);
  }
}

void OutputSet::commit() {
  const fs::path dir(dir_), staging(staging_);
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(staging))
    if (e.is_regular_file()) names.push_back(fs::relative(e.path(), staging).generic_string());
  std::sort(names.begin(), names.end());
  write_one(staging / kManifestFile, [&](std::ostream& out) { out << manifest_text(names); });
  const HoldSignals hold;
  if (!fs::exists(dir)) {
    fs::rename(staging, dir);
  } else {
    if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("{} is not a folder", dir_));
    if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error(fmt::format("cannot put the new set in place of {}: {}", dir_, reason()));
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging, ec); // the old set, if there was one
}

void OutputSet::adopt(const std::string& path, const std::string& name) const {
  const fs::path to = fs::path(staging_) / name;
  fs::create_directories(to.parent_path());
  std::error_code ec;
  fs::create_hard_link(path, to, ec);
  if (ec) fs::copy_file(path, to, fs::copy_options::overwrite_existing);
}

RowStream RowStream::create(const std::string& path) {
  RowStream s;
  s.path_ = path;
  s.fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s.fd_ < 0) throw std::runtime_error(fmt::format("cannot create {}: {}", path, reason()));
  return s;
}

RowStream RowStream::resume(const std::string& path, std::uint64_t bytes, const std::string& sha256,
                            const std::function<void(std::string_view)>& line) {
  RowStream s;
  s.path_ = path;
  s.fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (s.fd_ < 0) throw std::runtime_error(fmt::format("cannot open {}: {}", path, reason()));
  std::string chunk(1 << 16, '\0');
  std::string partial; // a line not yet ended
  while (s.bytes_ < bytes) {
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(chunk.size(), bytes - s.bytes_));
    const ::ssize_t got = ::read(s.fd_, chunk.data(), want);
    if (got < 0) throw std::runtime_error(fmt::format("cannot read {}: {}", path, reason()));
    if (got == 0)
      throw std::runtime_error(
          fmt::format("{} is shorter ({} bytes) than when the checkpoint was written ({})", path, s.bytes_, bytes));
    const std::string_view piece(chunk.data(), static_cast<std::size_t>(got));
    s.sha_.update(piece);
    s.bytes_ += piece.size();
    if (line) {
      std::size_t from = 0;
      for (std::size_t nl = piece.find('\n'); nl != std::string_view::npos; nl = piece.find('\n', from)) {
        partial += piece.substr(from, nl - from);
        line(partial);
        partial.clear();
        from = nl + 1;
      }
      partial += piece.substr(from);
    }
  }
  if (s.sha_.hex() != sha256)
    throw std::runtime_error(fmt::format("{} has changed since the checkpoint was written", path));
  if (::ftruncate(s.fd_, static_cast<::off_t>(bytes)) != 0 || ::lseek(s.fd_, 0, SEEK_END) < 0)
    throw std::runtime_error(fmt::format("cannot cut {} back to the checkpoint's: {}", path, reason()));
  return s;
}

RowStream::RowStream(RowStream&& o) noexcept
    : path_(std::move(o.path_)), fd_(std::exchange(o.fd_, -1)), buffer_(std::move(o.buffer_)), bytes_(o.bytes_),
      sha_(o.sha_) {}

RowStream& RowStream::operator=(RowStream&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = std::exchange(o.fd_, -1);
    buffer_ = std::move(o.buffer_);
    bytes_ = o.bytes_;
    sha_ = o.sha_;
  }
  return *this;
}

RowStream::~RowStream() {
  if (fd_ >= 0) ::close(fd_);
}

void RowStream::append(std::string_view rows) {
  buffer_ += rows;
  bytes_ += rows.size();
  sha_.update(rows);
  if (!in_memory() && buffer_.size() >= (1U << 20)) write_buffer();
}

void RowStream::write_buffer() {
  for (std::size_t at = 0; at < buffer_.size();) {
    const ::ssize_t n = ::write(fd_, buffer_.data() + at, buffer_.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(fmt::format("cannot write {}: {}", path_, n < 0 ? reason() : "write failed"));
    at += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void RowStream::sync() {
  if (in_memory()) return;
  write_buffer();
  if (::fsync(fd_) != 0) throw std::runtime_error(fmt::format("cannot write {}: {}", path_, reason()));
}

void RowStream::close() {
  if (fd_ < 0) return;
  write_buffer();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw std::runtime_error(fmt::format("cannot write {}: {}", path_, reason()));
}

void write_output_set(const std::string& dir, const std::vector<OutputFile>& files) {
  OutputSet set(dir);
  set.write(files);
  set.commit();
}

void OutputSet::write(const std::vector<std::pair<std::string, std::string>>& files) const {
  std::vector<OutputFile> writers;
  for (const auto& [name, contents] : files)
    writers.push_back({name, [&c = contents](std::ostream& out) { out << c; }});
  write(writers);
}

void write_output_set(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  OutputSet set(dir);
  set.write(files);
  set.commit();
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const fs::path tmp = p.parent_path() /
      (fitted_name(p.filename().string(), ".dqlcs-tmp-", kPidRoom) + std::to_string(static_cast<long>(::getpid())));
  try {
    write_one(tmp, [&](std::ostream& out) { out << contents; });
    fs::rename(tmp, p);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void write_output_file(const std::string& path, const std::string& contents) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  const bool made_dir = !fs::exists(dir, ec);
  write_file_atomically(path, contents);
  // Into a set's folder (a plot beside a run's outputs), or a folder made for it, the file joins
  // that folder's set: the next set there replaces it, rather than refusing the folder for a file
  // that is not its own.
  const std::string name = p.filename().string();
  if (name == kManifestFile || (!made_dir && !fs::exists(dir / kManifestFile, ec))) return;
  auto names = manifest_names(dir);
  if (!names.insert(name).second) return;
  write_file_atomically((dir / kManifestFile).string(), manifest_text({names.begin(), names.end()}));
}

std::optional<OutputDir> OutputDir::open(const std::string& dir, std::string& error, Use use,
                                         std::string_view argument) {
  std::error_code ec;
  const auto resolved = resolve_out_folder(dir, error);
  if (!resolved) {
    error = fmt::format("{} {}: {}", argument, dir, error);
    return std::nullopt;
  }
  const fs::path p(*resolved);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
    error = fmt::format("{} {}: it is a file, not a folder", argument, dir);
    return std::nullopt;
  }
  if (use == Use::shard && fs::exists(p / kShardManifestFile, ec)) {
    // a shard's own folder: the shard checks its manifest, and goes on with its runs
  } else if (const std::string why = why_not_replaceable(p); !why.empty()) {
    error = fmt::format("{} {}: {}", argument, dir, why);
    return std::nullopt;
  } else if (use == Use::shard && fs::exists(p / kManifestFile, ec)) {
    error = fmt::format("{} {}: it holds an output set, which a shard's runs would mix with; give a new or "
                        "empty folder for the shard",
                        argument, dir);
    return std::nullopt;
  }
  // The topmost folder this call creates: it and those under it go again if left empty.
  fs::path created;
  for (fs::path a = p; !a.empty() && !fs::exists(a, ec); a = a.parent_path()) {
    created = a;
    if (a == a.parent_path()) break;
  }
  fs::create_directories(p, ec);
  if (ec) {
    error = fmt::format("{} {}: cannot create it: {}", argument, dir, ec.message());
    return std::nullopt;
  }
  // The set is written beside the folder: its parent must take new entries.
  const fs::path parent = p.parent_path();
  if (::access(parent.c_str(), W_OK) != 0 || ::access(p.c_str(), W_OK) != 0) {
    error = fmt::format("{} {}: cannot write there: {}", argument, dir, reason());
    return std::nullopt;
  }
  const int fd = ::open(p.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    error = fmt::format("{} {}: cannot open it: {}", argument, dir, reason());
    return std::nullopt;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    error = errno == EWOULDBLOCK
        ? fmt::format("{} {}: another dqlcs process is writing into it; wait for it, or give another folder", argument,
                      dir)
        : fmt::format("{} {}: cannot lock it: {}", argument, dir, reason());
    ::close(fd);
    return std::nullopt;
  }
  return OutputDir(p.string(), fd, created.string());
}

OutputDir& OutputDir::operator=(OutputDir&& o) noexcept {
  if (this != &o) {
    release();
    dir_ = std::move(o.dir_);
    fd_ = std::exchange(o.fd_, -1);
    created_ = std::exchange(o.created_, {});
  }
  return *this;
}

void OutputDir::release() {
  if (fd_ < 0) return;
  std::error_code ec;
  if (!created_.empty()) // a failed run leaves no empty folder behind, nor the parents it made
    for (fs::path d = fs::path(dir_); !d.empty() && fs::is_empty(d, ec); d = d.parent_path()) {
      fs::remove(d, ec);
      if (d == fs::path(created_) || ec) break;
    }
  ::close(fd_); // closing releases the lock
  fd_ = -1;
}

OutputDir::~OutputDir() { release(); }

} // namespace dqlcs::app
