// The output directory of `apfc run`: results are staged in DIR/.partial-PID and moved in only
// when complete, so a failed run leaves DIR as it was. Only apfc's own result files are ever
// replaced or removed, and only regular files: a user's directory named like one (fig3.png/) is
// never touched (the run then fails with exit status 4). Every filesystem error is returned as a
// message, never thrown.
#pragma once

#include <string>
#include <vector>

namespace apfc::cli {

// The files a run may write into DIR (a comparison run adds compare/trajectory.csv and
// compare/summary.json).
const std::vector<std::string>& resultFileNames();

class ResultDir {
 public:
  // Creates dir if missing, removes stale DIR/.partial-PID folders of processes no longer alive,
  // and makes this run's stage. error() is non-empty if any of it failed.
  explicit ResultDir(const std::string& dir);
  ~ResultDir();  // removes the stage (whatever was not committed)
  ResultDir(const ResultDir&) = delete;
  ResultDir& operator=(const ResultDir&) = delete;

  const std::string& error() const { return error_; }
  const std::string& dir() const { return dir_; }
  // Where this run writes its files until commit().
  std::string stage(const std::string& file = "") const;
  // Moves the staged files into dir, replacing the result files there and removing the result
  // files of an earlier run that this one did not write (stale figures). Checks every target
  // first: if one is a directory or a non-regular file, nothing moves and the error says which.
  // Returns "" on success.
  std::string commit();

 private:
  std::string dir_, stage_, error_;
};

}  // namespace apfc::cli
