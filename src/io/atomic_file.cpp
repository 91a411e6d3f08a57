#include "arplace/io/atomic_file.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace arplace::io {
namespace {

std::atomic<unsigned long> tempCounter{0};

// Symbolic links followed before giving up (Linux's own limit, ELOOP).
constexpr int kMaxSymlinkHops = 40;

std::string errnoText(int error) { return std::strerror(error); }

// The path for a message: a NUL byte would cut the message, so such a path is quoted.
std::string shown(const std::filesystem::path& path) {
  const std::string& s = path.native();
  return s.find('\0') == std::string::npos ? s : quoteForMessage(s);
}

[[noreturn]] void failWrite(const std::filesystem::path& path, const std::string& problem) {
  throw InvalidInput(shown(path), "", "cannot write: " + problem);
}

[[noreturn]] void failRead(const std::filesystem::path& path, const std::string& problem) {
  throw InvalidInput(shown(path), "", problem);
}

// What a stat mode is, for "not a regular file (a FIFO)".
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

// Writes all of `content` to `fd`, resuming after short writes and signals; false with errno set.
bool writeAll(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

void writeStdout(std::string_view content) {
  const std::size_t written = content.empty() ? 0 : std::fwrite(content.data(), 1, content.size(), stdout);
  if (written != content.size() || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int error = errno;
    throw InvalidInput("- (stdout)", "", "cannot write: " + errnoText(error != 0 ? error : EIO));
  }
}

// The file a chain of symbolic links ends at (itself when `path` is no link); the chain's last
// name when that file does not exist yet. Only the last component is followed: a temporary file
// beside the result renames over it within one directory.
std::filesystem::path followLinks(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  for (int hop = 0; hop < kMaxSymlinkHops; ++hop) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
    if (ec) failWrite(path, "cannot read the symbolic link " + p.string() + ": " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  failWrite(path, errnoText(ELOOP));
}

// An existing device, FIFO or socket: written in place. Opening does not wait for a FIFO's reader.
void writeInPlace(const std::filesystem::path& path, std::string_view content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    failWrite(path, error == ENXIO ? std::string("a FIFO that no process is reading") : errnoText(error));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);  // then writes wait for a slow reader
  if (!writeAll(fd, content)) {
    const int error = errno;
    ::close(fd);
    failWrite(path, errnoText(error));
  }
  if (::close(fd) != 0 && errno != EINTR) failWrite(path, "cannot close: " + errnoText(errno));
}

// An unnamed file in the directory of `target` (O_TMPFILE), or -1 when the file system has none.
int openUnnamedBeside(const std::filesystem::path& path, const std::filesystem::path& target, mode_t mode) {
  const std::filesystem::path dir = target.parent_path().empty() ? "." : target.parent_path();
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, mode);
  if (fd >= 0) return fd;
  const int error = errno;
  if (error == EOPNOTSUPP || error == EISDIR || error == EINVAL) return -1;  // no O_TMPFILE there
  failWrite(path, errnoText(error) + " (creating a file in " + dir.string() + ")");
}

// Gives the unnamed file `fd` the name `temp`; false with errno set when this process may not.
bool linkUnnamed(int fd, const std::string& temp) {
  if (::linkat(fd, "", AT_FDCWD, temp.c_str(), AT_EMPTY_PATH) == 0) return true;  // CAP_DAC_READ_SEARCH
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  return ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temp.c_str(), AT_SYMLINK_FOLLOW) == 0;
}

// A regular file or a new one (the header's contract): the content goes to an unnamed file
// (O_TMPFILE), which is synced, linked as the temporary name and renamed over the target, so a
// process killed while writing leaves nothing behind; only between the link and the rename does
// the temporary name exist. Where the file system has no unnamed files, or /proc is missing for
// the link, the temporary file is named from the start (created exclusively, removed on failure).
void replaceAtomically(const std::filesystem::path& path, const std::filesystem::path& target,
                       std::string_view content) {
  const std::string temp = temporaryPathBeside(target);
  struct stat old {};
  const mode_t mode = ::stat(target.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0666;
  int fd = openUnnamedBeside(path, target, mode);
  bool named = false;
  auto abandon = [&](int error, const std::string& step, bool open) {
    if (open) ::close(fd);
    if (named) std::remove(temp.c_str());
    failWrite(path, errnoText(error) + " (" + step + ")");
  };
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (fd < 0) {
      fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);  // never clobbers
      if (fd < 0) failWrite(path, errnoText(errno) + " (creating the temporary file " + temp + ")");
      named = true;
    }
    if (old.st_mode != 0 && ::fchmod(fd, mode) != 0) abandon(errno, "setting the mode", true);  // past the umask
    if (!writeAll(fd, content)) abandon(errno, "writing " + temp, true);
    if (::fsync(fd) != 0) abandon(errno, "syncing " + temp, true);
    if (named || linkUnnamed(fd, temp)) break;
    ::close(fd);  // no way to name the unnamed file: write it again, named
    fd = -1;
  }
  named = true;
  if (::close(fd) != 0) abandon(errno, "closing " + temp, false);
  if (std::rename(temp.c_str(), target.c_str()) != 0)
    abandon(errno, "renaming " + temp + " over " + target.string(), false);

  syncDirectoryOf(target);  // the rename itself durable
}

}  // namespace

std::string temporaryPathBeside(const std::filesystem::path& target) {
  return target.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(tempCounter.fetch_add(1));
}

void syncDirectoryOf(const std::filesystem::path& file) {
  std::filesystem::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  const int dirFd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd >= 0) {
    ::fsync(dirFd);
    ::close(dirFd);
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  if (path.empty()) failWrite(path, "empty path");
  if (path.native() == kStdoutPath) return writeStdout(content);
  if (path.native().find('\0') != std::string::npos) failWrite(path, "the path contains a NUL byte");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) failWrite(path, "is a directory");
    if (!S_ISREG(st.st_mode)) return writeInPlace(path, content);
  } else if (errno != ENOENT) {
    failWrite(path, errnoText(errno));
  }
  replaceAtomically(path, followLinks(path), content);
}

std::string readFile(const std::filesystem::path& path, std::uintmax_t limit) {
  if (path.native().find('\0') != std::string::npos)
    failRead(path, "cannot read: the path contains a NUL byte");
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it unread.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) failRead(path, "cannot read: " + errnoText(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    failRead(path, "cannot read: " + errnoText(error));
  }
  const auto tooLarge = [&](const std::string& size) {
    ::close(fd);
    failRead(path, "cannot read: file too large: " + size + " (limit " + std::to_string(limit) + " bytes)");
  };
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    failRead(path, std::string("cannot read: not a regular file (") + kindOf(st.st_mode) + ")");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > limit) tooLarge(std::to_string(st.st_size) + " bytes");
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      failRead(path, "cannot read: " + errnoText(error));
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > limit)
      tooLarge("more than the limit, it grew while being read");
    out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

void createOutputDirectory(const std::filesystem::path& dir, std::string_view field) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!ec && !std::filesystem::is_directory(dir, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  if (ec) throw InvalidInput(dir.string(), field, "cannot create the directory: " + ec.message());
}

}  // namespace arplace::io
