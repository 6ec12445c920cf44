// Outputs named on the command line, written atomically. An output directory is built in a staging
// directory beside the final path, which is renamed into place by Commit(); an output file is
// written to a temporary beside it and renamed. An output directory's missing parents are created,
// and removed again when it is not completed; an output file's directory must exist.
#ifndef IDCAL_CORE_RUN_DIRECTORY_H_
#define IDCAL_CORE_RUN_DIRECTORY_H_

#include <string>
#include <vector>

namespace idcal {

// Refuses an output file before any work is done: InputError naming `path` when it is a directory,
// when its directory does not exist or an ancestor is not a directory, when it is the file `input`
// (if given), or when it exists and force is false.
void CheckOutputFile(const std::string& path, bool force, const std::string& input = "");

// Writes content to `path` through "<path>.part-<pid>" and a rename (CheckOutputFile's rules with
// force). On failure the temporary is removed and an InputError names the path and the reason.
void WriteOutputFile(const std::string& path, const std::string& content);

// Owns a staging directory "<final_path>.tmp-<pid>-<counter>". The final directory appears only at
// Commit(), complete; if the object is destroyed without Commit() the staging directory is removed.
// While it lives, an flock(2) on "<final_path>.lock" (which also holds the process id, for
// people) claims the final path: a second process, or a second Create() in this one, is refused at
// once. The kernel releases the lock when the process ends however it ends, so a lock file left by
// a killed run never blocks (a reused process id cannot confuse it), and the next Create() of the
// same path removes the killed run's staging directories. Failed writes (a full disk, a read-only
// directory) throw IoError with the system's reason.
class RunDirectory {
 public:
  // Checks final_path and creates the staging directory (and the missing parents of final_path,
  // which are removed again unless the directory is committed, also as failed). Throws
  // InputError naming the path when final_path is a non-empty directory or a non-directory and
  // force is false, when an existing ancestor is not a directory, or when the staging directory
  // cannot be created.
  static RunDirectory Create(const std::string& final_path, bool force);

  RunDirectory(RunDirectory&& other) noexcept;
  RunDirectory& operator=(RunDirectory&& other) noexcept;
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;
  // Removes the staging directory unless committed; never throws.
  ~RunDirectory();

  // The path of name inside the staging directory. Throws std::logic_error once committed.
  std::string Path(const std::string& name) const;
  // Writes content to name inside the staging directory (via name + ".part" and a rename; creates
  // subdirectories of name as needed). Throws IoError on I/O failure (nothing of name is left),
  // std::logic_error once committed.
  void WriteFile(const std::string& name, const std::string& content);
  // Moves the staging directory to final_path, replacing whatever is there (an empty directory, or
  // anything when force was given): the old one is renamed to "<final_path>.old-<pid>" first and
  // removed afterwards. Throws InputError if final_path became non-empty meanwhile and force is
  // false, std::filesystem::filesystem_error if a rename fails, std::logic_error if already
  // committed. Afterwards the object is inert.
  void Commit();

  // For a run that failed part-way: writes FAILED.txt (the message) into the staging directory and
  // moves it to "<final_path>.failed-<pid>-<n>" (a fresh name), so the partial output stays for
  // inspection but never looks like a complete run. Returns that path; never throws (returns ""
  // and removes the staging directory if even this fails).
  std::string CommitAsFailed(const std::string& message) noexcept;
  // Bad input found after staging: the staging directory, the lock and the parents Create made
  // are removed (bad input writes nothing).
  void Abandon() noexcept { RemoveStaging(); }

  const std::string& final_path() const { return final_path_; }
  const std::string& staging_path() const { return staging_path_; }
  bool committed() const { return !active_; }

 private:
  RunDirectory(std::string final_path, std::string staging_path, bool force,
               std::vector<std::string> created_parents);
  void RemoveStaging() noexcept;
  void ReleaseLock() noexcept;
  void CheckActive(const char* what) const;

  std::string final_path_;
  std::string staging_path_;
  std::vector<std::string> created_parents_;  // outermost first
  std::string lock_path_;                     // "<final_path>.lock", ours until released
  int lock_fd_ = -1;                          // its descriptor, holding the flock
  bool force_ = false;
  bool active_ = false;  // true while the staging directory is ours and not yet committed
};

}  // namespace idcal

#endif  // IDCAL_CORE_RUN_DIRECTORY_H_
