#include <iterator>

#include <figures/setup_figures.h>
#include <fmt/format.h>
#include <rtb/figure.h>
#include <rtb/outputs.h>

#include <projection/errors.h>
#include <projection/site.h>

namespace rtb {

std::string runFigure(const FigureRequest& r) {
  // Everything checked, and every figure laid out, before anything is written.
  if (!(r.dpi >= 10 && r.dpi <= 1200))
    throw projection::InputError("<command line>", 0, "--dpi",
                                 fmt::format("must be within [10, 1200] (got {:g})", r.dpi));
  checkOutputDirectory(r.out);
  std::vector<projection::SiteOverride> set;
  for (const std::string& s : r.set)
    set.push_back(projection::parseSiteOverride(s));
  const projection::SiteProjection sp = projection::projectSite(
      r.site.empty() ? projection::defaultSite(set) : projection::loadSite(r.site, set));
  const std::vector<figures::SetupFigure> all =
      figures::setupFigures(sp, figures::FigureOptions{r.row});

  Outputs outputs(r.out);
  std::string names;
  for (const figures::SetupFigure& f : all) {
    for (figures::Format format :
         {figures::Format::Svg, figures::Format::Pdf, figures::Format::Png})
      figures::writeFigure(f, outputs.temp(f.name + std::string(figures::extensionOf(format))),
                           format, r.dpi);
    names += (names.empty() ? "" : ", ") + f.name;
  }
  outputs.commit();

  std::string out = fmt::format("rtb figure: {} figures of {} -> {}/: {} (.svg .pdf .png){}\n",
                                all.size(), sp.site.file, r.out, names,
                                sp.projector ? "" : "; the other three need a projector");
  for (const figures::SetupFigure& f : all) {
    fmt::format_to(std::back_inserter(out), "{}\n", f.title);
    for (const std::string& v : f.values)
      fmt::format_to(std::back_inserter(out), "  {}\n", v);
  }
  return out;
}

} // namespace rtb
