// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/io/file_access.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "io/scratch.h"
#include "wsm/io/file_error.h"

namespace wsm::io {

namespace {

std::string errno_text() { return std::strerror(errno); }

// Closes a descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::string content;
  read_file_into(path, content, max_bytes);
  return content;
}

void read_file_into(const std::filesystem::path& path, std::string& content, std::uint64_t max_bytes) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(name, "is a folder, not a file");
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw FileError(name, "cannot open: " + errno_text());
  const off_t size = ::lseek(f.fd, 0, SEEK_END);
  if (size < 0 || ::lseek(f.fd, 0, SEEK_SET) < 0) {
    throw FileError(name, "cannot determine the size (not a regular file?)");
  }
  if (static_cast<std::uint64_t>(size) > max_bytes) {
    throw FileError(name, "is " + std::to_string(size) + " bytes, more than the limit of " +
                              std::to_string(max_bytes));
  }
  content.resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::read(f.fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(name, "read failed: " + errno_text());
    if (n == 0) break;  // the file shrank while reading
    done += static_cast<std::size_t>(n);
  }
  content.resize(done);
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::string name = path.string();
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  // A unique temporary name in the same folder, so that rename() is atomic (same file system).
  static std::atomic<unsigned> counter{0};
  // Built by append: GCC 12 gives a false -Wrestrict for chained operator+ here.
  std::string tmp_name(".");
  tmp_name.append(path.filename().string());
  tmp_name.append(".tmp.");
  tmp_name.append(std::to_string(::getpid()));
  tmp_name.append(".");
  tmp_name.append(std::to_string(counter++));
  const std::filesystem::path tmp = dir / tmp_name;
  Fd f{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
  if (f.fd < 0) throw FileError(name, "cannot create a temporary file in '" + dir.string() +
                                          "': " + errno_text());
  auto fail = [&](const std::string& what) {
    const std::string err = errno_text();
    ::close(f.fd);
    f.fd = -1;
    ::unlink(tmp.c_str());
    throw FileError(name, what + ": " + err);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(f.fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(f.fd) != 0) fail("flush to disk failed");
  if (::close(f.fd) != 0) {
    f.fd = -1;
    fail("close failed");
  }
  f.fd = -1;
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = errno_text();
    ::unlink(tmp.c_str());
    throw FileError(name, "cannot replace the file: " + err);
  }
}

}  // namespace wsm::io
