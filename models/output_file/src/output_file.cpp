#include "gleanmer/output_file/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

namespace gleanmer::output_file {
namespace {

std::string reason(int err) {
  return std::strerror(err);
}

// Names that stand for a process's open files: written in place even when they lead to a
// regular file (the shell's redirection must not be replaced by a rename).
bool isStandardStream(const std::string& path) {
  return path == "/dev/stdout" || path == "/dev/stderr" || path.starts_with("/dev/fd/") ||
         path.starts_with("/proc/");
}

std::string folderOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::atomic<unsigned> g_temporaries{0};

}  // namespace

// The file descriptor, the write buffer and the first error.
class OutputFile::Buffer : public std::streambuf {
 public:
  static constexpr std::size_t kBytes = 64 * 1024;

  explicit Buffer(const std::string& path) : path_(path), bytes_(kBytes) {
    if (path.empty()) throw OutputFileError("output file: the path is empty");
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) throw OutputFileError(path + ": cannot write: is a folder");
    if (isStandardStream(path) || (exists && !S_ISREG(st.st_mode))) {
      fd_ = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
      if (fd_ < 0) throw OutputFileError(path + ": cannot write: " + reason(errno));
    } else {
      target_ = path;
      struct stat lst {};
      if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
        // Replace the file the link names, not the link.
        char resolved[PATH_MAX];
        if (::realpath(path.c_str(), resolved) != nullptr) target_ = resolved;
      }
      std::string name = ".";
      name += std::filesystem::path(target_).filename().string();
      name += '.';
      name += std::to_string(::getpid());
      name += '.';
      const std::string prefix = (std::filesystem::path(folderOf(target_)) / name).string();
      for (;;) {
        temporary_ = prefix + std::to_string(g_temporaries++) + ".tmp";
        // 0666: the process's umask applies, as for any file it creates.
        fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd_ >= 0) break;
        if (errno == EEXIST) continue;
        const int err = errno;
        temporary_.clear();
        throw OutputFileError(path + ": cannot write: " + reason(err));
      }
    }
    setp(bytes_.data(), bytes_.data() + bytes_.size());
  }

  ~Buffer() override { discard(); }

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  bool direct() const { return temporary_.empty() && target_.empty(); }
  void onFailure(std::function<void()> f) { on_failure_ = std::move(f); }

  // False (error() names the problem, the temporary removed) if a write, the close or the
  // rename failed.
  bool tryCommit() {
    if (committed_) return true;
    drain();
    if (fd_ >= 0 && ::close(fd_) != 0 && !failed()) fail(errno);
    fd_ = -1;
    if (failed()) {
      discard();
      return false;
    }
    if (!temporary_.empty() && ::rename(temporary_.c_str(), target_.c_str()) != 0) {
      error_ = path_ + ": cannot rename the finished file into place: " + reason(errno);
      discard();
      return false;
    }
    temporary_.clear();
    committed_ = true;
    return true;
  }

  void discard() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
    temporary_.clear();
    setp(nullptr, nullptr);
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }

  int sync() override { return drain() ? 0 : -1; }

 private:
  // Writes the buffered bytes; false once a write has failed.
  bool drain() {
    if (failed() || fd_ < 0) {
      if (pbase() != nullptr) setp(pbase(), epptr());
      return !failed();
    }
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        fail(n < 0 ? errno : ENOSPC);
        return false;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(bytes_.data(), bytes_.data() + bytes_.size());
    return true;
  }

  void fail(int err) {
    if (failed()) return;
    error_ = path_ + ": cannot write: " + reason(err);
    setp(bytes_.data(), bytes_.data() + bytes_.size());
    if (on_failure_) on_failure_();
  }

  std::string path_;
  std::string target_;     // the regular file the temporary replaces (empty: direct)
  std::string temporary_;  // the temporary while it exists
  int fd_ = -1;
  std::vector<char> bytes_;
  std::string error_;
  bool committed_ = false;
  std::function<void()> on_failure_;
};

OutputFile::OutputFile(std::string path)
    : path_(std::move(path)),
      buffer_(std::make_unique<Buffer>(path_)),
      stream_(std::make_unique<std::ostream>(buffer_.get())) {}

OutputFile::~OutputFile() = default;

std::ostream& OutputFile::stream() {
  return *stream_;
}

void OutputFile::write(std::string_view bytes) {
  stream_->write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (failed()) throw OutputFileError(error());
}

void OutputFile::write(std::span<const std::uint8_t> bytes) {
  write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

bool OutputFile::failed() const {
  return buffer_->failed();
}

const std::string& OutputFile::error() const {
  return buffer_->error();
}

void OutputFile::onFailure(std::function<void()> callback) {
  buffer_->onFailure(std::move(callback));
}

void OutputFile::commit() {
  if (!buffer_->tryCommit()) throw OutputFileError(buffer_->error());
}

bool OutputFile::tryCommit() {
  return buffer_->tryCommit();
}

void OutputFile::discard() {
  buffer_->discard();
}

bool OutputFile::direct() const {
  return buffer_->direct();
}

void OutputFile::writeFile(const std::string& path, std::string_view bytes) {
  OutputFile f(path);
  f.write(bytes);
  f.commit();
}

void OutputFile::writeFile(const std::string& path, std::span<const std::uint8_t> bytes) {
  OutputFile f(path);
  f.write(bytes);
  f.commit();
}

namespace {

// Lexically: "out", "./out/" and "/cwd/out" are the same folder.
bool sameFolder(const std::string& a, const std::string& b) {
  auto norm = [](const std::string& p) {
    std::filesystem::path n = std::filesystem::absolute(p).lexically_normal();
    return n.has_filename() ? n : n.parent_path();
  };
  return norm(a) == norm(b);
}

std::string writableFolderProblem(const std::string& folder) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) return "the folder " + folder + " does not exist";
  if (!S_ISDIR(st.st_mode)) return folder + " is not a folder";
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return "the folder " + folder + " is not writable";
  return "";
}

}  // namespace

std::string outputFileProblem(const std::string& path, const std::string& created_folder) {
  if (path.empty()) return "the path is empty";
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return "is a folder";
    if (isStandardStream(path) || !S_ISREG(st.st_mode)) {
      return ::access(path.c_str(), W_OK) == 0 ? "" : "not writable: " + reason(errno);
    }
  }
  if (!created_folder.empty() && sameFolder(folderOf(path), created_folder)) return "";
  return writableFolderProblem(folderOf(path));
}

std::string outputFolderProblem(const std::string& path) {
  if (path.empty()) return "the path is empty";
  std::filesystem::path p(path);
  std::error_code ec;
  while (!p.empty() && !std::filesystem::exists(p, ec))
    p = p.parent_path();
  return writableFolderProblem(p.empty() ? std::string(".") : p.string());
}

}  // namespace gleanmer::output_file
