#include "idcal/core/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "idcal/core/error.h"

namespace idcal {
namespace fs = std::filesystem;
namespace {

// Distinguishes staging directories created by one process.
std::atomic<unsigned> staging_counter{0};

// Strips trailing separators so that "out/" and "out" name the same directory.
std::string StripTrailingSlashes(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  return path;
}

// True when path exists (without following a final symlink).
bool Exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(path, ec));
}

// True when path exists and may not be replaced without force: anything but an empty directory.
bool IsOccupied(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (!fs::exists(status)) return false;
  if (!fs::is_directory(status)) return true;
  return !fs::is_empty(path, ec) || ec;
}

// The nearest existing ancestor of `path` must be a directory; returns the missing ancestors,
// outermost first. Throws InputError naming `path` otherwise.
std::vector<fs::path> MissingParents(const fs::path& path, const std::string& what) {
  std::vector<fs::path> missing;
  for (fs::path p = path.parent_path(); !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    const fs::file_status status = fs::status(p, ec);
    if (fs::exists(status)) {
      if (!fs::is_directory(status)) {
        throw InputError(path.string(), 0, "",
                         "cannot create the " + what + ": '" + p.string() + "' is not a directory");
      }
      break;
    }
    missing.insert(missing.begin(), p);
    if (p == p.parent_path()) break;
  }
  return missing;
}

// Creates the missing parents of `path`; returns them, outermost first.
std::vector<std::string> CreateParents(const fs::path& path, const std::string& what) {
  std::vector<std::string> created;
  for (const fs::path& p : MissingParents(path, what)) {
    std::error_code ec;
    if (!fs::create_directory(p, ec) && ec) {
      for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ec);
      throw IoError(p.string(), "create the directory", ec.value());
    }
    created.push_back(p.string());
  }
  return created;
}

// Writes all of `content` to `fd`; false with errno set on failure.
bool WriteAll(int fd, const std::string& content) {
  for (size_t written = 0; written < content.size();) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

// Writes `content` to the new file `path` (which must not exist: O_EXCL | O_NOFOLLOW), mode
// 0644, closed and flushed; on failure removes it and throws IoError with the system's reason.
void WriteNewFile(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, "create", errno);
  int error = 0;
  if (!WriteAll(fd, content)) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(path.c_str());
    throw IoError(path, "write", error);
  }
}

// Removes the directories CreateParents made, innermost first, where they are empty.
void RemoveCreated(const std::vector<std::string>& created) noexcept {
  for (auto it = created.rbegin(); it != created.rend(); ++it) {
    std::error_code ec;
    fs::remove(*it, ec);  // fails, harmlessly, on a directory that is not empty
  }
}

// Removes the staging directories "<target>.tmp-<pid>-<n>": called with the target's lock held,
// so every one of them belongs to a run that ended without removing it (killed by SIGKILL).
void RemoveStaleStaging(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp-";
  std::error_code ec;
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 20 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos || !digits(name.substr(prefix.size(), dash - prefix.size())) ||
        !digits(name.substr(dash + 1))) {
      continue;  // not a staging directory's name
    }
    std::error_code remove_ec;
    fs::remove_all(it->path(), remove_ec);
  }
}

// Claims "<target>.lock" for this process with an exclusive flock held on its open descriptor
// (returned) until ReleaseLock. A lock file whose process has ended holds no flock and is taken
// over; one locked by a running process is an InputError, raised before any work is done. The
// file is re-checked after locking, since the holder unlinks it when it ends.
int ClaimLock(const std::string& target, const std::string& lock) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(lock, "create the lock file", errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char text[32] = {0};
      const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
      ::close(fd);
      if (error != EWOULDBLOCK) throw IoError(lock, "lock", error);
      const std::string holder = n > 0 ? std::string(text, static_cast<size_t>(n)) : "unknown";
      throw InputError(target, 0, "",
                       "an idcal process (pid " + holder + ") is already writing this output "
                       "directory (it holds '" + lock + "')");
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(lock.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) !=
                                         static_cast<ssize_t>(pid.size())) {
        const int error = errno;
        ::unlink(lock.c_str());
        ::close(fd);
        throw IoError(lock, "write the lock file", error);
      }
      return fd;
    }
    ::close(fd);  // the holder removed the file as it ended: lock the one now under the name
  }
  throw InputError(target, 0, "", "cannot claim the lock file '" + lock + "': it keeps changing");
}

// The InputError raised when final_path may not be replaced.
InputError OccupiedError(const std::string& final_path) {
  return InputError(final_path, 0, "",
                    "output directory already exists and is not empty (use --force to replace it)");
}

}  // namespace

void CheckOutputFile(const std::string& path, bool force, const std::string& input) {
  if (path.empty()) throw InputError("output file path is empty");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path, 0, "", "is a directory (--out names a file)");
  const std::vector<fs::path> missing = MissingParents(path, "output file");
  if (!missing.empty()) {
    throw InputError(path, 0, "", "cannot create the output file: directory '" +
                                      missing.front().string() + "' does not exist");
  }
  if (!fs::exists(status)) return;
  if (!input.empty() && fs::equivalent(path, input, ec)) {
    throw InputError(path, 0, "", "the output is the input file '" + input + "'");
  }
  if (!force) throw InputError(path, 0, "", "output file exists (use --force to replace it)");
}

void WriteOutputFile(const std::string& path, const std::string& content) {
  CheckOutputFile(path, /*force=*/true);
  // A new file of a unique name beside the output (mkstemp: O_CREAT | O_EXCL, so a file or link
  // planted under any name is never opened or written through), then renamed into place.
  std::string part = path + ".part-XXXXXX";
  const int fd = ::mkstemp(part.data());
  if (fd < 0) throw IoError(path, "create a staging file beside", errno);
  int error = 0;
  if (!WriteAll(fd, content)) error = errno;
  if (::fchmod(fd, 0644) != 0 && error == 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(part.c_str(), path.c_str()) != 0) error = errno;
  if (error == 0) return;
  ::unlink(part.c_str());
  throw IoError(path, "write", error);
}

RunDirectory RunDirectory::Create(const std::string& final_path, bool force) {
  const std::string target = StripTrailingSlashes(final_path);
  if (target.empty()) throw InputError("output directory path is empty");
  if (!force && IsOccupied(target)) throw OccupiedError(target);
  {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(target, ec);
    if (!force && fs::exists(status) && !fs::is_directory(status)) {
      throw InputError(target, 0, "", "exists and is not a directory (use --force to replace it)");
    }
  }
  std::vector<std::string> created = CreateParents(target, "output directory");
  const std::string lock = target + ".lock";
  int lock_fd = -1;
  try {
    lock_fd = ClaimLock(target, lock);
  } catch (...) {
    RemoveCreated(created);
    throw;
  }
  RemoveStaleStaging(target);
  // create_directory returns false when the name is taken, so pick the next counter value.
  const std::string prefix = target + ".tmp-" + std::to_string(::getpid()) + "-";
  for (;;) {
    std::string staging = prefix + std::to_string(staging_counter++);
    std::error_code ec;
    if (fs::create_directory(staging, ec)) {
      RunDirectory run(target, std::move(staging), force, std::move(created));
      run.lock_path_ = lock;
      run.lock_fd_ = lock_fd;
      return run;
    }
    if (ec) {
      ::unlink(lock.c_str());
      ::close(lock_fd);
      RemoveCreated(created);
      throw IoError(staging, "create the staging directory", ec.value());
    }
  }
}

RunDirectory::RunDirectory(std::string final_path, std::string staging_path, bool force,
                           std::vector<std::string> created_parents)
    : final_path_(std::move(final_path)),
      staging_path_(std::move(staging_path)),
      created_parents_(std::move(created_parents)),
      force_(force),
      active_(true) {}

RunDirectory::RunDirectory(RunDirectory&& other) noexcept
    : final_path_(std::move(other.final_path_)),
      staging_path_(std::move(other.staging_path_)),
      created_parents_(std::move(other.created_parents_)),
      lock_path_(std::move(other.lock_path_)),
      lock_fd_(other.lock_fd_),
      force_(other.force_),
      active_(other.active_) {
  other.active_ = false;
  other.lock_path_.clear();
  other.lock_fd_ = -1;
}

RunDirectory& RunDirectory::operator=(RunDirectory&& other) noexcept {
  if (this != &other) {
    RemoveStaging();
    final_path_ = std::move(other.final_path_);
    staging_path_ = std::move(other.staging_path_);
    created_parents_ = std::move(other.created_parents_);
    ReleaseLock();
    lock_path_ = std::move(other.lock_path_);
    lock_fd_ = other.lock_fd_;
    force_ = other.force_;
    active_ = other.active_;
    other.active_ = false;
    other.lock_path_.clear();
    other.lock_fd_ = -1;
  }
  return *this;
}

RunDirectory::~RunDirectory() {
  RemoveStaging();
  ReleaseLock();
}

void RunDirectory::RemoveStaging() noexcept {
  if (!active_) return;
  std::error_code ec;
  fs::remove_all(staging_path_, ec);
  ReleaseLock();
  RemoveCreated(created_parents_);
  active_ = false;
}

// The file is removed while the flock is still held, then the descriptor closed (which drops it).
void RunDirectory::ReleaseLock() noexcept {
  if (!lock_path_.empty()) ::unlink(lock_path_.c_str());
  lock_path_.clear();
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
}

void RunDirectory::CheckActive(const char* what) const {
  if (!active_) throw std::logic_error(std::string("RunDirectory::") + what + " after Commit");
}

std::string RunDirectory::Path(const std::string& name) const {
  CheckActive("Path");
  return (fs::path(staging_path_) / name).string();
}

void RunDirectory::WriteFile(const std::string& name, const std::string& content) {
  const fs::path path = Path(name);
  const std::string part = path.string() + ".part";
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw IoError(path.parent_path().string(), "create the directory", ec.value());
  ::unlink(part.c_str());  // left by an earlier failed write of this name
  WriteNewFile(part, content);
  if (::rename(part.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(part.c_str());
    throw IoError(path.string(), "write", error);
  }
}

void RunDirectory::Commit() {
  CheckActive("Commit");
  if (!force_ && IsOccupied(final_path_)) throw OccupiedError(final_path_);
  std::string old_path;
  if (Exists(final_path_)) {
    old_path = final_path_ + ".old-" + std::to_string(::getpid());
    std::error_code ec;
    fs::remove_all(old_path, ec);  // left over from an interrupted run of this process id
    fs::rename(final_path_, old_path);
  }
  std::error_code ec;
  fs::rename(staging_path_, final_path_, ec);
  if (ec) {
    // Put the previous directory back before reporting.
    std::error_code restore_ec;
    if (!old_path.empty()) fs::rename(old_path, final_path_, restore_ec);
    throw fs::filesystem_error("cannot move run directory into place", staging_path_, final_path_,
                               ec);
  }
  active_ = false;
  ReleaseLock();
  if (!old_path.empty()) fs::remove_all(old_path, ec);
}

std::string RunDirectory::CommitAsFailed(const std::string& message) noexcept {
  if (!active_) return "";
  try {
    WriteFile("FAILED.txt", message + "\n");
    for (int n = 0; n < 1000; ++n) {
      const std::string target =
          final_path_ + ".failed-" + std::to_string(::getpid()) + "-" + std::to_string(n);
      if (Exists(target)) continue;
      std::error_code ec;
      fs::rename(staging_path_, target, ec);
      if (ec) break;
      active_ = false;
      ReleaseLock();
      return target;
    }
  } catch (...) {
  }
  RemoveStaging();
  active_ = false;
  return "";
}

}  // namespace idcal
