#include "app/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "app/scenario.hpp"

namespace augur::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLock = ".augur.lock";

// what a run writes into its folder (docs/output_schema.md)
bool augur_file(const std::string& name) {
  for (const char* f : {"run.h5", "run.xmf", "series.csv", "summary.json", "checkpoint.bin", "checkpoint.json", "scenario.yaml",
                        "source_path.txt", "particles", "plots.png", "run.h5.tmp", "series.csv.tmp", "run.xmf.tmp",
                        "checkpoint.bin.tmp", "summary.json.tmp", "checkpoint.json.tmp"})
    if (name == f) return true;
  return false;
}

// what augur sweep keeps beside a case's run: kept on --overwrite
bool sweep_file(const std::string& name) { return name == "log.txt" || name == "sweep_case.txt"; }

}  // namespace

RunFolder::RunFolder(const fs::path& dir, Use use) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw ScenarioError(dir.string() + ": the output folder is a file; give --out a folder");
  fs::create_directories(dir, ec);
  if (ec) throw ScenarioError(dir.string() + ": cannot create the output folder (" + ec.message() + "); give --out a folder you can write");
  const std::string lock = (dir / kLock).string();
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw ScenarioError(dir.string() + ": cannot write in the output folder (" + std::strerror(errno) +
                        "); give --out a folder you can write");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    if (::pread(fd_, pid, sizeof pid - 1, 0) < 0) pid[0] = 0;
    ::close(fd_);
    fd_ = -1;
    throw ScenarioError(dir.string() + ": another augur run (process " + std::string(pid[0] ? pid : "?") +
                        ") is writing this folder; wait for it to end, or give another --out");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
  }  // the pid is only for the message above
  if (use == Use::resume) return;
  std::string held;
  bool foreign = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kLock) continue;
    if (use == Use::overwrite && sweep_file(n)) continue;
    held += (held.empty() ? "" : ", ") + n;
    foreign = foreign || !augur_file(n);
  }
  if (held.empty()) return;
  if (use == Use::fresh || foreign) {
    ::close(fd_);
    fd_ = -1;
    if (held.size() > 120) held = held.substr(0, 117) + "...";
    throw ScenarioError(dir.string() + ": the output folder is not empty (" + held + "); " +
                        (foreign ? std::string("give --out a new or empty folder (--overwrite replaces only an earlier run's files)")
                                 : std::string("give --overwrite to replace the earlier run, --resume to continue it, or another --out")));
  }
  // overwrite: the earlier run's files go, so that none of them is read as this run's
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (augur_file(e.path().filename().string())) fs::remove_all(e.path(), ec);
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace augur::app
