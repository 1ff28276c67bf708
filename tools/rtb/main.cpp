// rtb: the software rasteriser research testbed's command line.
//
// Exit codes: 0 success; 2 bad input (one line on stderr naming the file, the field
// or line, and what is wrong; nothing written to stdout or to files).
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <rtb/explain.h>

#include <projection/errors.h>
#include <projection/site.h>

namespace {

constexpr int kExitBadInput = 2;

projection::Site siteFrom(const std::string& path) {
  return path.empty() ? projection::defaultSite() : projection::loadSite(path);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"rtb: software rasteriser research testbed", "rtb"};
  app.require_subcommand(1);

  std::string sitePath;
  bool asJson = false;
  CLI::App* explain = app.add_subcommand(
      "explain", "Every quantity of section 3.1 and the final matrices, for a site");
  explain->add_option("--site", sitePath,
                      "Site file (TOML); default: the built-in sites/gustavianum.toml");
  explain->add_flag("--json", asJson, "Print JSON instead of the text worksheet");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rtb: " << e.what() << " (see rtb --help)\n";
    return kExitBadInput;
  }

  try {
    if (explain->parsed()) {
      const projection::SiteProjection sp = projection::projectSite(siteFrom(sitePath));
      // Everything is computed before anything is written.
      const std::string out = asJson ? rtb::explainJson(sp).dump(2) + "\n" : rtb::explainText(sp);
      std::fwrite(out.data(), 1, out.size(), stdout);
    }
  } catch (const projection::InputError& e) {
    std::cerr << "rtb: " << e.what() << "\n";
    return kExitBadInput;
  }
  return 0;
}
