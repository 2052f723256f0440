#include "dqlcs/dsl/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace dqlcs::dsl {

namespace {

std::string size_text(std::uintmax_t bytes) {
  return bytes % kMiB == 0 ? fmt::format("{} MiB", bytes / kMiB) : fmt::format("{} bytes", bytes);
}

} // namespace

std::optional<std::string> read_text_file(const std::string& path, std::uintmax_t limit, std::string& error) {
  namespace fs = std::filesystem;
  if (std::any_of(path.begin(), path.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == '\x7f'; })) {
    error = "has a control character (a tab, a newline, ...) in its name, which no one means in a path";
    return std::nullopt;
  }
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    error = fmt::format("cannot be opened: {}", ec ? ec.message() : std::strerror(ENOENT));
    return std::nullopt;
  }
  if (fs::is_directory(st)) {
    error = "is a directory, not a file";
    return std::nullopt;
  }
  if (!fs::is_regular_file(st)) {
    error = "is not a regular file (a FIFO, device or socket); dqlcs reads only regular files";
    return std::nullopt;
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > limit) {
    error = fmt::format("is {}; at most {} are read", size_text(size), size_text(limit));
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = fmt::format("cannot be opened: {}", std::strerror(errno));
    return std::nullopt;
  }
  std::string bytes;
  bytes.resize(static_cast<std::size_t>(ec ? 0 : size));
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  // A file that grew since its size was taken: read on, but never past the limit.
  char chunk[65536];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > limit) {
      error = fmt::format("is more than {}; at most {} are read", size_text(limit), size_text(limit));
      return std::nullopt;
    }
  }
  if (in.bad()) {
    error = fmt::format("cannot be read: {}", std::strerror(errno));
    return std::nullopt;
  }
  return bytes;
}

} // namespace dqlcs::dsl
