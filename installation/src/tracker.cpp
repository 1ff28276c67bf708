#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <installation/tracker.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

namespace installation {

std::optional<TrackerPose> parseOpenTrack(std::span<const uint8_t> d) {
  if (d.size() != kOpenTrackBytes)
    return std::nullopt;
  double v[6];
  for (int k = 0; k < 6; ++k) {
    uint64_t bits = 0;
    for (int b = 7; b >= 0; --b) // little-endian, whatever this machine is
      bits = (bits << 8) | d[static_cast<size_t>(8 * k + b)];
    v[k] = std::bit_cast<double>(bits);
    if (!std::isfinite(v[k]) || std::abs(v[k]) > kMaxTrackerValue)
      return std::nullopt;
  }
  return TrackerPose{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

UdpTracker::UdpTracker(int port, bool loopbackOnly) : port_(port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("tracker: no UDP socket ({})", std::strerror(errno)));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(loopbackOnly ? INADDR_LOOPBACK : INADDR_ANY);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("tracker: cannot listen on UDP port {} ({})", port, std::strerror(err)));
  }
  const int on = 1; // the kernel's arrival time on each datagram (the latency starts there)
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port_ = ntohs(a.sin_port); // the port the system chose, for port 0
}

UdpTracker::~UdpTracker() {
  if (fd_ >= 0)
    ::close(fd_);
}

std::optional<UdpTracker::Latest> UdpTracker::poll() {
  std::optional<Latest> latest;
  uint8_t buf[512];
  alignas(cmsghdr) uint8_t control[CMSG_SPACE(sizeof(timespec))];
  for (;;) {
    iovec io{buf, sizeof buf};
    msghdr m{};
    m.msg_iov = &io;
    m.msg_iovlen = 1;
    m.msg_control = control;
    m.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &m, MSG_TRUNC);
    if (n < 0)
      break; // EAGAIN: nothing more waiting (or an error: tried again next frame)
    ++received_;
    const size_t size = static_cast<size_t>(n); // MSG_TRUNC: the datagram's real size
    const std::optional<TrackerPose> pose =
        size <= sizeof buf ? parseOpenTrack(std::span(buf, size)) : std::nullopt;
    if (!pose) {
      ++dropped_;
      continue;
    }
    // When it arrived: the kernel's time stamp (the real-time clock) carried over to the
    // steady clock; the time it is read where there is none.
    Clock::time_point arrived = Clock::now();
    for (cmsghdr* c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        const auto stamp = std::chrono::system_clock::time_point(
            std::chrono::duration_cast<std::chrono::system_clock::duration>(
                std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec)));
        const auto waited = std::chrono::system_clock::now() - stamp;
        if (waited >= std::chrono::system_clock::duration::zero())
          arrived -= std::chrono::duration_cast<Clock::duration>(waited);
      }
    latest = Latest{*pose, arrived};
  }
  return latest;
}

} // namespace installation
