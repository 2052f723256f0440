// Reading the files a user names: regular files only, up to a limit.
#include "../scratch_dir.hpp"
#include "dqlcs/dsl/text_file.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

using namespace dqlcs::dsl;
namespace fs = std::filesystem;

TEST_CASE("text file: a regular file is read whole, byte for byte", "[dsl]") {
  const fs::path dir = dqlcs::test::scratch_dir("dqlcs-text-file-test");
  fs::create_directories(dir);
  const std::string bytes = std::string("a = 1\r\n\0b", 9);
  std::ofstream(dir / "f.toml", std::ios::binary) << bytes;
  std::string error;
  const auto text = read_text_file((dir / "f.toml").string(), kMaxScenarioBytes, error);
  REQUIRE(text);
  CHECK(*text == bytes);
  fs::remove_all(dir);
}

TEST_CASE("text file: a directory, a FIFO, a device and a missing file are refused with the reason", "[dsl]") {
  const fs::path dir = dqlcs::test::scratch_dir("dqlcs-text-file-test");
  fs::create_directories(dir);
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0600) == 0);
  std::string error;
  CHECK_FALSE(read_text_file(dir.string(), kMaxScenarioBytes, error));
  CHECK(error == "is a directory, not a file");
  CHECK_FALSE(read_text_file((dir / "fifo").string(), kMaxScenarioBytes, error)); // would block forever
  CHECK(error.rfind("is not a regular file", 0) == 0);
  CHECK_FALSE(read_text_file("/dev/zero", kMaxScenarioBytes, error)); // would grow without end
  CHECK(error.rfind("is not a regular file", 0) == 0);
  CHECK_FALSE(read_text_file((dir / "none").string(), kMaxScenarioBytes, error));
  CHECK(error == "cannot be opened: No such file or directory");
  fs::remove_all(dir);
}

TEST_CASE("text file: a file over the limit is refused before it is read", "[dsl]") {
  const fs::path dir = dqlcs::test::scratch_dir("dqlcs-text-file-test");
  fs::create_directories(dir);
  std::ofstream(dir / "big.toml") << std::string(2 * kMiB + 1, '#');
  std::string error;
  CHECK_FALSE(read_text_file((dir / "big.toml").string(), 2 * kMiB, error));
  CHECK(error == "is 2097153 bytes; at most 2 MiB are read");
  CHECK(read_text_file((dir / "big.toml").string(), 2 * kMiB + 1, error));
  fs::remove_all(dir);
}
