// A run folder belongs to one run at a time: an exclusive lock on DIR/.augur.lock
// (flock, released when the run ends or its process dies), and a new run refuses a
// folder that holds anything unless told to overwrite it; then Augur's own files of
// the earlier run are removed first, so none is left stale.
#pragma once

#include <filesystem>

namespace augur::app {

class RunFolder {
 public:
  enum class Use { fresh, overwrite, resume };
  // Creates dir if needed and locks it; throws ScenarioError naming the folder and the fix when
  // another process holds it, it cannot be created or written, or (fresh) it is not empty.
  RunFolder(const std::filesystem::path& dir, Use use);
  RunFolder(RunFolder&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunFolder& operator=(RunFolder&&) = delete;
  ~RunFolder();

 private:
  int fd_ = -1;
};

}  // namespace augur::app
