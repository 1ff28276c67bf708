// Head tracking (rtb installation --tracker udp:PORT): eye positions from a tracker speaking
// OpenTrack's UDP protocol — each datagram six little-endian doubles x, y, z (centimetres),
// yaw, pitch, roll (degrees) — mapped into the site frame by the site's [tracker] table.
// Malformed datagrams are counted and dropped; the run goes on.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>

#include <glm/glm.hpp>

namespace installation {

inline constexpr size_t kOpenTrackBytes = 48;
// The largest |value| a datagram may carry (cm or degrees): beyond it, malformed.
inline constexpr double kMaxTrackerValue = 1e5;

struct TrackerPose {
  glm::dvec3 position{0.0}; // the tracker's units (OpenTrack: cm)
  glm::dvec3 yawPitchRoll{0.0};
};

// One datagram; nullopt for one of another size or with a value not finite or beyond
// kMaxTrackerValue.
std::optional<TrackerPose> parseOpenTrack(std::span<const uint8_t> datagram);

// A UDP socket on 127.0.0.1 (or every interface) receiving OpenTrack datagrams, read
// without blocking.
class UdpTracker {
public:
  using Clock = std::chrono::steady_clock;
  // Port 0: one the system chooses (port() tells). Throws std::runtime_error naming the port
  // when it cannot be bound.
  explicit UdpTracker(int port, bool loopbackOnly = false);
  ~UdpTracker();
  UdpTracker(const UdpTracker&) = delete;
  UdpTracker& operator=(const UdpTracker&) = delete;

  // Reads every datagram waiting; the newest well-formed one, with when it arrived (the
  // kernel's time stamp).
  struct Latest {
    TrackerPose pose;
    Clock::time_point arrived;
  };
  std::optional<Latest> poll();

  uint64_t received() const { return received_; }
  uint64_t dropped() const { return dropped_; }
  int port() const { return port_; }

private:
  int fd_ = -1;
  int port_ = 0;
  uint64_t received_ = 0, dropped_ = 0;
};

} // namespace installation
