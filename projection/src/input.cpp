#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iterator>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <projection/errors.h>
#include <projection/input.h>

namespace projection {
namespace {

// Closes a file descriptor on every way out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0)
      ::close(fd);
  }
};

std::string sizeText(size_t bytes) {
  if (bytes >= (size_t(1) << 20) && bytes % (size_t(1) << 20) == 0)
    return fmt::format("{} MiB", bytes >> 20);
  return fmt::format("{} bytes", bytes);
}

// Length of the valid UTF-8 sequence of a printable character starting at s[i], or 0.
size_t printableUtf8(std::string_view s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c >= 0x20 && c < 0x7f)
    return 1;
  size_t n = 0;
  uint32_t cp = 0;
  if ((c & 0xe0) == 0xc0) {
    n = 2;
    cp = c & 0x1f;
  } else if ((c & 0xf0) == 0xe0) {
    n = 3;
    cp = c & 0x0f;
  } else if ((c & 0xf8) == 0xf0) {
    n = 4;
    cp = c & 0x07;
  } else {
    return 0;
  }
  if (i + n > s.size())
    return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80)
      return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3f);
  }
  const uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < least[n] || cp > 0x10ffff || (cp >= 0xd800 && cp < 0xe000))
    return 0; // overlong, out of range or a surrogate
  if (cp >= 0x80 && cp < 0xa0)
    return 0; // C1 controls (a terminal may act on them)
  return n;
}

} // namespace

std::string readInputFile(const std::string& path, std::string_view what, size_t maxBytes) {
  auto fail = [&](const std::string& why) { return InputError(path, 0, "", why); };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0)
    throw fail(fmt::format("cannot open {} ({})", what, std::strerror(errno)));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw fail(fmt::format("cannot read {} ({})", what, std::strerror(errno)));
  if (S_ISDIR(st.st_mode))
    throw fail(fmt::format("cannot read {}: it is a directory", what));
  if (!S_ISREG(st.st_mode))
    throw fail(fmt::format("cannot read {}: not a regular file (a FIFO, device or socket)", what));
  if (static_cast<uint64_t>(st.st_size) > maxBytes)
    throw fail(fmt::format("{} is too large ({} bytes; at most {} are read)", what, st.st_size,
                           sizeText(maxBytes)));
  std::string bytes;
  bytes.resize(static_cast<size_t>(st.st_size));
  size_t have = 0;
  for (;;) {
    if (have == bytes.size()) {
      if (bytes.size() > maxBytes)
        throw fail(fmt::format("{} is too large (more than {})", what, sizeText(maxBytes)));
      bytes.resize(bytes.size() + 4096); // a file that grows, or reports no size (/proc)
    }
    const ssize_t n = ::read(f.fd, bytes.data() + have, bytes.size() - have);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0)
      throw fail(fmt::format("cannot read {} ({})", what, std::strerror(errno)));
    if (n == 0)
      break;
    have += static_cast<size_t>(n);
  }
  bytes.resize(have);
  return bytes;
}

std::string printable(std::string_view text, size_t maxChars) {
  std::string out;
  auto to = std::back_inserter(out);
  size_t i = 0;
  while (i < text.size() && out.size() < maxChars) {
    if (const size_t n = printableUtf8(text, i)) {
      std::copy_n(text.begin() + static_cast<std::ptrdiff_t>(i), n, to);
      i += n;
      continue;
    }
    const unsigned char c = static_cast<unsigned char>(text[i++]);
    const char* named = c == '\n' ? "n" : c == '\t' ? "t" : c == '\r' ? "r" : nullptr;
    if (named != nullptr)
      fmt::format_to(to, "\\{}", named);
    else
      fmt::format_to(to, "\\x{:02x}", c);
  }
  if (i < text.size())
    fmt::format_to(to, "... ({} more bytes)", text.size() - i);
  return out;
}

std::string quote(std::string_view text, size_t maxChars) {
  std::string out = "\"";
  out.append(printable(text, maxChars)).push_back('"');
  return out;
}

} // namespace projection
