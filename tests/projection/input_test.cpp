// projection/input: files read within bounds (regular files only), and input made
// printable in messages.
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <projection/errors.h>
#include <projection/input.h>
#include <projection/site.h>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::Scratch;

namespace {

std::string refusal(const std::string& path, size_t maxBytes = 1024) {
  try {
    projection::readInputFile(path, "site file", maxBytes);
  } catch (const projection::InputError& e) {
    REQUIRE(e.file() == path);
    return e.what();
  }
  FAIL("accepted " << path);
  return "";
}

} // namespace

TEST_CASE("input files: regular files only, within their bound", "[projection][input]") {
  Scratch s;
  REQUIRE(projection::readInputFile(s.write("a.toml", "x = 1\n"), "site file", 1024) == "x = 1\n");
  REQUIRE(projection::readInputFile(s.write("b.toml", std::string(1024, 'x')), "site file", 1024)
              .size() == 1024);
  REQUIRE(refusal(s.write("c.toml", std::string(1025, 'x'))).find("too large") !=
          std::string::npos);
  REQUIRE(refusal((s.dir / "missing.toml").string()).find("No such file") != std::string::npos);
  REQUIRE(refusal(s.dir.string()).find("it is a directory") != std::string::npos);
  // A FIFO is refused without waiting for a writer; devices are refused unread.
  const fs::path fifo = s.dir / "fifo.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  REQUIRE(refusal(fifo.string()).find("not a regular file") != std::string::npos);
  REQUIRE(refusal("/dev/zero").find("not a regular file") != std::string::npos);
  REQUIRE(refusal("/dev/urandom").find("not a regular file") != std::string::npos);
  fs::create_symlink("/dev/zero", s.dir / "zero.toml");
  REQUIRE(refusal((s.dir / "zero.toml").string()).find("not a regular file") != std::string::npos);
  // A sparse file larger than the bound is refused by its size, before it is read.
  const fs::path big = s.dir / "big.toml";
  s.write("big.toml", "");
  fs::resize_file(big, std::uintmax_t(4) << 30);
  REQUIRE(refusal(big.string(), projection::kMaxTextFileBytes).find("too large") !=
          std::string::npos);
  // Through the site loader: the same one line, exit 2 in rtb (tests/tools).
  REQUIRE_THROWS_WITH(projection::loadSite(s.dir.string()), Catch::Contains("it is a directory"));
}

TEST_CASE("messages: input is escaped and shortened", "[projection][input]") {
  using projection::printable;
  REQUIRE(printable("plain text") == "plain text");
  REQUIRE(printable("a\nb\tc\rd") == "a\\nb\\tc\\rd");
  REQUIRE(printable(std::string("nul\0after", 9)) == "nul\\x00after");
  REQUIRE(printable("\x1b[31mred\x1b[0m") == "\\x1b[31mred\\x1b[0m");
  REQUIRE(printable("\x7f") == "\\x7f");
  REQUIRE(printable("caf\xc3\xa9") == "caf\xc3\xa9"); // valid UTF-8 kept
  REQUIRE(printable("\xc2\x9b"
                    "2J") == "\\xc2\\x9b2J");     // C1 control (CSI) escaped
  REQUIRE(printable("\xc3") == "\\xc3");          // a cut sequence
  REQUIRE(printable("\xc0\xaf") == "\\xc0\\xaf"); // overlong
  REQUIRE(printable(std::string(100000, 'v'), 10) == "vvvvvvvvvv... (99990 more bytes)");
  REQUIRE(projection::quote("x\ny") == "\"x\\ny\"");
  // InputError applies it to every part, so that what() is one printable line that a
  // NUL does not cut short.
  const projection::InputError e(std::string("f\0.toml", 7), 3, "a\nb",
                                 std::string("bad \x1b[2J") + std::string(5000, 'x'));
  const std::string w = e.what();
  REQUIRE(w.find("f\\x00.toml:3: a\\nb: bad \\x1b[2J") == 0);
  REQUIRE(w.size() < 1000);
  for (char c : w)
    REQUIRE(static_cast<unsigned char>(c) >= 0x20);
}
