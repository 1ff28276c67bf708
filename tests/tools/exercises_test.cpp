// docs/exercises.md's answers, computed by the program: every quoted command line of the page
// is run, and each value it states compared with what rtb prints (docs/exercises.md, at the
// top, says how a line reads). The page cannot drift from the program.
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace fs = std::filesystem;
using testutil::Scratch;
using testutil::slurp;

namespace {

struct Check {
  std::string key, op, value; // op "=" or "<"
};

struct Claim {
  int line = 0;
  std::string exercise;
  std::string args; // after "rtb "
  std::vector<Check> checks;
};

std::string ascii(const std::string& s) {
  // The page may write U+2212 for minus.
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 3, "\xe2\x88\x92") == 0) {
      out += '-';
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<Claim> claims(const std::string& page, int& exercises) {
  std::istringstream in(page);
  std::string text, exercise;
  std::vector<Claim> out;
  const std::regex command(R"(^> `rtb ([^`]*)`: (.*)$)");
  const std::regex check(R"(`([^`]+)` (=|<) ([-+0-9.e]+))");
  exercises = 0;
  for (int n = 1; std::getline(in, text); ++n) {
    if (text.rfind("### ", 0) == 0) {
      exercise = text.substr(4);
      ++exercises;
    }
    std::smatch m;
    if (!std::regex_match(text, m, command))
      continue;
    Claim c{n, exercise, m[1].str(), {}};
    const std::string rest = ascii(m[2].str());
    for (auto it = std::sregex_iterator(rest.begin(), rest.end(), check);
         it != std::sregex_iterator(); ++it)
      c.checks.push_back({(*it)[1].str(), (*it)[2].str(), (*it)[3].str()});
    out.push_back(c);
  }
  return out;
}

// Half a unit of the last digit written: "0.707" holds within 0.0005, "2" within 0.5.
double tolerance(const std::string& v) {
  const size_t dot = v.find('.');
  const size_t end = v.find_first_of("eE");
  const size_t digits =
      dot == std::string::npos ? 0 : (end == std::string::npos ? v.size() : end) - dot - 1;
  double t = 0.5 * std::pow(10.0, -static_cast<double>(digits));
  if (end != std::string::npos)
    t *= std::pow(10.0, std::stod(v.substr(end + 1)));
  return t;
}

// A dotted path into JSON: object keys, and array indices as numbers.
const nlohmann::json* at(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* o = &j;
  std::istringstream parts(path);
  for (std::string p; std::getline(parts, p, '.');) {
    if (o->is_array()) {
      const size_t i = std::stoul(p);
      if (i >= o->size())
        return nullptr;
      o = &(*o)[i];
    } else if (o->is_object() && o->contains(p)) {
      o = &(*o)[p];
    } else {
      return nullptr;
    }
  }
  return o;
}

// The number after "key = " on the line of rtb's text output that starts with the key.
bool textValue(const std::string& out, const std::string& key, double& value) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, key.size() + 3, key + " = ") != 0)
      continue;
    value = std::stod(line.substr(start + key.size() + 3));
    return true;
  }
  return false;
}

} // namespace

TEST_CASE("docs/exercises.md: every answer is what rtb explain and rtb figure print",
          "[tools][docs]") {
  int exercises = 0;
  const std::vector<Claim> all =
      claims(slurp(fs::path(RTB_SOURCE_DIR) / "docs/exercises.md"), exercises);
  CHECK(exercises >= 12);
  std::map<std::string, int> perExercise;
  for (const Claim& c : all) {
    INFO("docs/exercises.md:" << c.line << " (" << c.exercise << "): rtb " << c.args);
    REQUIRE(!c.checks.empty());
    perExercise[c.exercise] += static_cast<int>(c.checks.size());
    // Run as the page says, in a directory of its own (rtb figure --out fig writes there).
    Scratch s;
    const testutil::Run run = testutil::rtb(c.args, "", s.dir);
    const int exitCode = run.exitCode;
    const std::string& out = run.out;
    const std::string& err = run.err;
    INFO(err);
    const bool json = c.args.find("--json") != std::string::npos;
    nlohmann::json j;
    if (json && exitCode == 0)
      j = nlohmann::json::parse(out);
    for (const Check& k : c.checks) {
      INFO("`" << k.key << "` " << k.op << " " << k.value);
      const double expected = std::stod(k.value);
      double got = 0;
      if (k.key == "exit") {
        got = exitCode;
      } else {
        REQUIRE(exitCode == 0);
        if (json) {
          const nlohmann::json* v = at(j, k.key);
          REQUIRE(v != nullptr);
          REQUIRE(v->is_number());
          got = v->get<double>();
        } else {
          REQUIRE(textValue(out, k.key, got));
        }
      }
      INFO("rtb gives " << got);
      if (k.op == "<")
        CHECK(std::abs(got) < expected);
      else
        CHECK(std::abs(got - expected) <= tolerance(k.value) * (1 + 1e-12));
    }
  }
  // Every exercise has its answer checked.
  CHECK(static_cast<int>(perExercise.size()) == exercises);
}
