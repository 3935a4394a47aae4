#pragma once
// A file that the products write: whole or absent.
//
// A regular-file target (or one that does not exist yet) is written to a temporary name in the
// same folder (".<name>.<pid>.<n>.tmp"), every write checked, then flushed, closed and renamed
// over the target by commit(). A file abandoned before commit() (an error, an exception, a
// failed write) is removed, so readers never see a partial file. A target that is not a regular
// file (/dev/stdout, /dev/full, a FIFO, anything under /dev or /proc) is written directly, with
// the same checks. A symbolic link is followed: the file it names is replaced.
//
// Streaming writers (VCD, bus trace) write through stream(): the first failed write is
// remembered (failed(), error()), later writes are dropped, onFailure() lets the owner stop its
// run, and commit() throws. Errors are one line naming the path, e.g.
// "/dev/full: cannot write: No space left on device".

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gleanmer::output_file {

class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  // Creates the temporary (or opens a non-regular target); OutputFileError if it cannot.
  explicit OutputFile(std::string path);
  ~OutputFile();  // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream();
  void write(std::string_view bytes);  // OutputFileError at once if this write fails
  void write(std::span<const std::uint8_t> bytes);

  bool failed() const;
  const std::string& error() const;  // the one-line message of the first failure
  // Called once, at the first failed write (e.g. to stop a simulation promptly).
  void onFailure(std::function<void()> callback);

  // Flushes, closes and renames onto the target; OutputFileError (temporary removed) if any
  // write, the close or the rename failed. A second call does nothing.
  void commit();
  // The same without an exception: false (error() says why, the temporary removed) where
  // commit() would throw. For callers that must not throw, e.g. after SystemC's coroutines ran
  // (AddressSanitizer loses track of the stack when an exception is thrown there).
  bool tryCommit();
  // Removes the temporary without committing (also what the destructor does).
  void discard();

  const std::string& path() const { return path_; }
  bool direct() const;  // written in place (not a regular file)

  // Whole-file convenience: open, write, commit.
  static void writeFile(const std::string& path, std::string_view bytes);
  static void writeFile(const std::string& path, std::span<const std::uint8_t> bytes);

 private:
  class Buffer;
  std::string path_;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

// Checks made before a run starts, for paths given on the command line. An empty string when
// the path can be written, otherwise the problem in a few words (the caller names the option):
//   file:   not empty, not a directory; its folder exists and is writable (or, for an existing
//           non-regular target such as /dev/stdout, the target itself is writable)
//   folder: not empty; an existing folder that is writable, or one that can be created (its
//           nearest existing ancestor is a writable folder)
// `created_folder` (e.g. a run's --out, checked with outputFolderProblem) is a folder the caller
// creates before it writes the file: a file directly in it passes.
std::string outputFileProblem(const std::string& path, const std::string& created_folder = "");
std::string outputFolderProblem(const std::string& path);

}  // namespace gleanmer::output_file
