#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <installation/script.h>
#include <rtb/installation.h>
#include <rtb/outputs.h>

#include <projection/errors.h>
#include <scene/image_io.h>

namespace rtb {

std::string runInstallation(InstallationRequest r) {
  // Everything checked before a window opens.
  if (!r.dump.empty())
    checkOutputDirectory(r.dump);
  if (!r.script.empty()) {
    r.app.script = installation::loadScript(r.script);
    r.app.scripted = true;
  }
  const installation::AppResult res = installation::runApp(r.app);
  if (!r.dump.empty()) {
    Outputs out(r.dump);
    {
      std::ofstream f(out.temp("state.json"), std::ios::binary);
      f << res.stateJson;
      if (!f)
        throw projection::InputError(r.dump, 0, "--dump", "cannot write state.json");
    }
    scene::writeRgba8(out.temp("frame.png"), res.width, res.height, res.frameRgba);
    scene::writeRgba8(out.temp("projector.png"), res.width, res.height, res.shownRgba);
    scene::writeRgba8(out.temp("template.png"), res.templateWidth, res.templateHeight,
                      res.templateRgba);
    if (r.app.stereo != installation::Stereo::None) {
      scene::writeRgba8(out.temp("frame_left.png"), res.eyeWidth, res.eyeHeight, res.eyeRgba[0]);
      scene::writeRgba8(out.temp("frame_right.png"), res.eyeWidth, res.eyeHeight, res.eyeRgba[1]);
    }
    if (r.app.stereo == installation::Stereo::TwoWindows)
      scene::writeRgba8(out.temp("projector_right.png"), res.eyeWidth, res.eyeHeight,
                        res.rightShownRgba);
    out.commit();
  }
  return fmt::format("rtb installation: {} frames, median {:.2f} ms a frame ({:.1f} Hz), draw "
                     "{:.2f} ms{}",
                     res.counts.frames, res.counts.msMedian,
                     res.counts.msMedian > 0 ? 1e3 / res.counts.msMedian : 0.0,
                     res.counts.drawMsMedian, r.dump.empty() ? "" : " -> " + r.dump);
}

} // namespace rtb
