#include "isocloud/codegen/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "temporaries.h"

namespace isocloud::codegen {

namespace fs = std::filesystem;

namespace {

// `path` with every symbolic link along the last component followed (as
// open() would), so that the link's target is what gets replaced.
fs::path follow_links(fs::path path) {
  for (int hops = 0; hops < 40; ++hops) {
    struct stat s {};
    if (lstat(path.c_str(), &s) != 0 || !S_ISLNK(s.st_mode)) return path;
    const fs::path link = fs::read_symlink(path);
    path = link.is_absolute() ? link : path.parent_path() / link;
  }
  throw std::runtime_error("too many levels of symbolic links");
}

bool is_written_through(mode_t mode) { return S_ISCHR(mode) || S_ISBLK(mode) || S_ISFIFO(mode); }

}  // namespace

OutputFile::OutputFile(const fs::path& target, std::string_view extension)
    : target_(target), extension_(extension), guard_(std::make_unique<SignalGuard>()) {
  if (target == "-") {
    through_ = STDOUT_FILENO;
    return;
  }
  // A device or FIFO is opened by the name given: /dev/stdout and -o >(cmd)
  // are links to pipes, whose link text ("pipe:[123]") is no path.
  if (struct stat given {}; stat(target.c_str(), &given) == 0 && is_written_through(given.st_mode)) {
    through_ = open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (through_ < 0) fail(std::strerror(errno));
    return;
  }
  try {
    final_ = follow_links(target);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  struct stat s {};
  if (stat(final_.c_str(), &s) != 0 && errno != ENOENT) fail(std::strerror(errno));
  existed_ = s.st_mode != 0;
  if (S_ISDIR(s.st_mode)) fail("it is a folder");
  if (existed_ && !S_ISREG(s.st_mode)) fail("it is neither a file, a device nor a FIFO");
  mode_ = s.st_mode & 07777;
  owner_ = s.st_uid;
  group_ = s.st_gid;
  const fs::path folder = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  if (std::error_code ignored; !fs::is_directory(folder, ignored)) fail("no such folder");
  try {
    temporary_ = std::make_unique<TemporaryFile>(folder, final_.filename().string(), extension_);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

OutputFile::~OutputFile() {
  if (through_ > STDOUT_FILENO) close(through_);
}

void OutputFile::fail(const std::string& why) const {
  throw OutputError("cannot write '" + target_.string() + "': " + why);
}

void OutputFile::write(std::string_view bytes) {
  const int fd = temporary_ && !staged_ ? temporary_->descriptor() : through_;
  if (const int error = write_all(fd, bytes); error != 0) fail(std::strerror(error));
}

const fs::path& OutputFile::staging_path() {
  if (through_ >= 0 && !temporary_) {
    try {
      temporary_ = std::make_unique<TemporaryFile>(fs::temp_directory_path(), "isocloud-output", extension_);
    } catch (const std::exception& e) {
      fail(e.what());
    }
    staged_ = true;
  }
  temporary_->close();  // the writer opens the file by name, or replaces it (as a linker does)
  return temporary_->path();
}

void OutputFile::copy_staged_through() {
  const int in = open(temporary_->path().c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) fail(std::strerror(errno));
  char buffer[1 << 16];
  int error = 0;
  for (ssize_t n; error == 0 && (n = read(in, buffer, sizeof buffer)) != 0;)
    error = n < 0 ? (errno == EINTR ? 0 : errno) : write_all(through_, {buffer, static_cast<std::size_t>(n)});
  close(in);
  if (error != 0) fail(std::strerror(error));
}

void OutputFile::commit() {
  if (through_ >= 0) {
    if (staged_) copy_staged_through();
    return;
  }
  try {
    temporary_->close();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  const char* staged = temporary_->path().c_str();
  if (existed_) {
    [[maybe_unused]] const int not_owner = chown(staged, owner_, group_);  // allowed to root only, mostly
    if (chmod(staged, mode_) != 0) fail(std::strerror(errno));
  }
  if (rename(staged, final_.c_str()) != 0) fail(std::strerror(errno));
  temporary_->release();
}

void write_output(const fs::path& path, std::string_view text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

}  // namespace isocloud::codegen
