// An output file of any command, written whole or not at all, and never
// clobbering what is not a regular file (issue 15, items 1, 8 and 9). What
// the target may be (docs/architecture.md, "Output files"):
// - "-": standard output, written through;
// - a character or block device or a FIFO: opened in place and written through;
// - a symbolic link: followed to its final target, which is written as below
//   (the link stays a link);
// - a regular file or a new name: the bytes go to a temporary beside it (the
//   same folder, so the same file system), renamed over it by commit(), with
//   the replaced file's permission bits and, where allowed, owner; a new file
//   gets the umask's default;
// - a folder, a socket or anything else: refused.
// Until the output is destroyed, SIGINT, SIGTERM and SIGHUP (where their action
// is the default) remove the temporary and end the process; SIGXFSZ and
// SIGPIPE are ignored, so that a write past the size limit or to a pipe whose
// reader has gone fails as any write does.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace isocloud::codegen {

class TemporaryFile;
class SignalGuard;

// What OutputFile throws: "cannot write 'TARGET': REASON".
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  // `extension` ends the temporary's name (an image library reads the format
  // from it). Throws OutputError.
  explicit OutputFile(const std::filesystem::path& target, std::string_view extension = {});
  ~OutputFile();  // without commit(), removes the temporary
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Appends bytes. Throws OutputError.
  void write(std::string_view bytes);
  // For a writer that takes a file name (the image library, the linker): a
  // file it may write or replace whole, instead of write(); commit() takes
  // its bytes. Beside the target, or in $TMPDIR where the target is written through.
  const std::filesystem::path& staging_path();
  // Makes the output final. Throws OutputError.
  void commit();
  // Throws OutputError with `why` (the output is not made final).
  [[noreturn]] void fail(const std::string& why) const;

 private:
  void copy_staged_through();

  std::filesystem::path target_;  // as given
  std::filesystem::path final_;   // the symbolic links followed
  std::string extension_;
  std::unique_ptr<SignalGuard> guard_;
  std::unique_ptr<TemporaryFile> temporary_;  // beside final_ (replaced), or in $TMPDIR (staged)
  int through_ = -1;                          // the descriptor written through, or -1
  bool staged_ = false;
  bool existed_ = false;
  mode_t mode_ = 0;  // of the file replaced
  uid_t owner_ = 0;
  gid_t group_ = 0;
};

// Writes `text` as an output file. Throws OutputError.
void write_output(const std::filesystem::path& path, std::string_view text);

}  // namespace isocloud::codegen
