// The project's one way to write a file: AtomicFileWriter. Bytes go to a temporary file in the
// target's folder, "<path>.tmp.<host>.<pid>.<counter>" (unique across hosts sharing a folder,
// processes and threads), which is fsync'ed, renamed over `path`, and the folder fsync'ed. A reader,
// a concurrent writer or a resumed run therefore sees either the old file or a complete new one,
// never a partial write: two writers of one path both succeed and the last rename wins; a writer
// killed mid-write leaves the old file and at most its own temporary (whose name says whose).
// Parent folders are created. Failures are std::runtime_error naming the path and the reason,
// and leave the old file as it was.
#pragma once

#include <string>
#include <string_view>

namespace ttlab::experiments {

class AtomicFileWriter {
 public:
  // Creates parent folders and the temporary file.
  explicit AtomicFileWriter(std::string path);
  // Without commit() (an exception, an early return) the temporary is removed, `path` untouched.
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view bytes);
  // fsync, rename over the path, fsync the folder. Call once.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& temporaryPath() const { return tmp_; }

 private:
  [[noreturn]] void fail(const std::string& action, int error);

  std::string path_;
  std::string tmp_;
  int fd_ = -1;
};

// A fresh name next to `path` for a temporary that some other program (gnuplot) fills; the
// caller renames it over `path`.
std::string uniqueTemporaryPath(const std::string& path);

void writeFileAtomically(const std::string& path, std::string_view content);

// Whole file as a string; throws std::runtime_error naming the path if it cannot be read.
std::string readFile(const std::string& path);

}  // namespace ttlab::experiments
