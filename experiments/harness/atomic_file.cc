#include "experiments/harness/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ttlab::experiments {

namespace {

std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "host";
  std::string out(name);
  for (char& c : out) {
    if (c == '/' || c == '.') c = '_';  // a host name must not add folders or fake extensions
  }
  return out;
}

std::string parentFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// Makes the rename itself durable: without it a power cut may forget the new directory entry.
int fsyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  // Some file systems refuse fsync on a directory; the rename has happened either way.
  return rc == EINVAL || rc == EROFS ? 0 : rc;
}

}  // namespace

std::string uniqueTemporaryPath(const std::string& path) {
  static std::atomic<std::uint64_t> counter{0};
  static const std::string host = hostName();
  return path + ".tmp." + host + "." + std::to_string(::getpid()) + "." +
         std::to_string(counter.fetch_add(1));
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw std::runtime_error("cannot write a file with an empty path");
  const std::filesystem::path target(path_);
  if (target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("cannot write " + path_ + ": cannot create folder " +
                               target.parent_path().string() + ": " + ec.message());
    }
  }
  tmp_ = uniqueTemporaryPath(path_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create temporary " + tmp_, errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::fail(const std::string& action, int error) {
  const std::string why = std::strerror(error);
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
    fd_ = -1;
  }
  throw std::runtime_error("cannot write " + path_ + ": " + action + ": " + why);
}

void AtomicFileWriter::write(std::string_view bytes) {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::write after commit: " + path_);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing " + tmp_, errno);
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::commit twice: " + path_);
  if (::fsync(fd_) != 0) fail("flushing " + tmp_, errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp_.c_str());
    throw std::runtime_error("cannot write " + path_ + ": closing " + tmp_ + ": " +
                             std::strerror(error));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp_.c_str());
    throw std::runtime_error("cannot write " + path_ + ": renaming " + tmp_ + ": " +
                             std::strerror(error));
  }
  if (const int error = fsyncFolder(parentFolder(path_)); error != 0) {
    throw std::runtime_error("cannot write " + path_ + ": flushing its folder: " +
                             std::strerror(error));
  }
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  AtomicFileWriter writer(path);
  writer.write(content);
  writer.commit();
}

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error("cannot read " + path + ": it is a folder");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read " + path);
  return text.str();
}

}  // namespace ttlab::experiments
