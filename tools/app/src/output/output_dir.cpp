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

/// `.<name>.dqlcs-new-` beside `dir`: the prefix of its sets being written.
fs::path staging_prefix(const fs::path& dir) {
  return dir.parent_path() / ("." + dir.filename().string() + ".dqlcs-new-");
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

/// Whether dqlcs may replace `dir`: missing, empty, or a set it wrote (its manifest; or, from
/// before manifests, one of the files a run, sweep, report or calibration writes).
bool replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (fs::is_empty(dir, ec)) return true;
  for (const char* mark : {kManifestFile, "summary.json", "sweep.json", "report.json", "calibration.csv",
                           "checkpoint.dqlcs", "shard.dqlcs"})
    if (fs::exists(dir / mark, ec)) return true;
  return false;
}

} // namespace

OutputSet::OutputSet(const std::string& dir_text) : dir_(fs::path(dir_text).lexically_normal().string()) {
  const fs::path dir(dir_);
  if (!replaceable(dir))
    throw std::runtime_error(fmt::format("{} holds files dqlcs did not write; give a new or empty folder", dir_text));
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
  write_one(staging / kManifestFile, [&](std::ostream& out) {
    out << fmt::format("# {} output set: these files, written together\n", kToolVersion);
    for (const auto& n : names) out << n << '\n';
  });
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
  const fs::path tmp = fs::path(path + fmt::format(".dqlcs-tmp-{}", static_cast<long>(::getpid())));
  try {
    write_one(tmp, [&](std::ostream& out) { out << contents; });
    fs::rename(tmp, p);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

std::optional<OutputDir> OutputDir::open(const std::string& dir, std::string& error) {
  std::error_code ec;
  const fs::path p(dir);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
    error = fmt::format("--out {}: it is a file, not a folder", dir);
    return std::nullopt;
  }
  if (!replaceable(p)) {
    error = fmt::format("--out {}: it holds files dqlcs did not write (no {} in it); give a new or empty folder, "
                        "since a run replaces its --out folder as a whole",
                        dir, kManifestFile);
    return std::nullopt;
  }
  // The topmost folder this call creates: it and those under it go again if left empty.
  fs::path created;
  for (fs::path a = p.lexically_normal(); !a.empty() && !fs::exists(a, ec); a = a.parent_path()) {
    created = a;
    if (a == a.parent_path()) break;
  }
  fs::create_directories(p, ec);
  if (ec) {
    error = fmt::format("--out {}: cannot create it: {}", dir, ec.message());
    return std::nullopt;
  }
  // The set is written beside the folder: its parent must take new entries.
  const fs::path parent = p.lexically_normal().has_parent_path() ? p.lexically_normal().parent_path() : fs::path(".");
  if (::access(parent.c_str(), W_OK) != 0 || ::access(p.c_str(), W_OK) != 0) {
    error = fmt::format("--out {}: cannot write there: {}", dir, reason());
    return std::nullopt;
  }
  const int fd = ::open(p.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    error = fmt::format("--out {}: cannot open it: {}", dir, reason());
    return std::nullopt;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    error = errno == EWOULDBLOCK
        ? fmt::format("--out {}: another dqlcs process is writing into it; wait for it, or give another folder", dir)
        : fmt::format("--out {}: cannot lock it: {}", dir, reason());
    ::close(fd);
    return std::nullopt;
  }
  return OutputDir(dir, fd, created.string());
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
    for (fs::path d = fs::path(dir_).lexically_normal(); !d.empty() && fs::is_empty(d, ec); d = d.parent_path()) {
      fs::remove(d, ec);
      if (d == fs::path(created_) || ec) break;
    }
  ::close(fd_); // closing releases the lock
  fd_ = -1;
}

OutputDir::~OutputDir() { release(); }

} // namespace dqlcs::app
