// rtb installation: the live installation (installation/app.h), with scripted input and the
// state, the last frame and the template written at the end (--dump DIR).
#pragma once

#include <string>

#include <installation/app.h>

namespace rtb {

struct InstallationRequest {
  installation::AppOptions app;
  std::string script; // JSON lines (installation/script.h); empty: none
  std::string dump;   // directory for state.json, frame.png, template.png (stereo: each eye's
                      // frame_left.png, frame_right.png); empty: none
};

// Runs it and returns the line to print. Throws projection::InputError for bad input
// (before any window opens), std::runtime_error when SDL cannot open its windows.
std::string runInstallation(InstallationRequest request);

} // namespace rtb
