#include "hazsim/io/atomic_file.hpp"

#include "hazsim/core/error.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace hazsim {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> temporary_counter{0};

void fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) {
    throw InputError(path.string(), "", std::string("cannot open for sync: ") + std::strerror(errno));
  }
  const int status = ::fsync(fd);
  const int fsync_errno = errno; // before close() can change it
  ::close(fd);
  // Some file systems refuse fsync on a directory (EINVAL); the rename is still atomic there.
  if (status != 0 && fsync_errno != EINVAL) {
    throw InputError(path.string(), "", std::string("fsync failed: ") + std::strerror(fsync_errno));
  }
}
} // namespace

AtomicFile::AtomicFile(fs::path destination) : destination_(std::move(destination)) {
  const fs::path directory = destination_.parent_path();
  if (!directory.empty()) {
    std::error_code error;
    fs::create_directories(directory, error);
    if (error) {
      throw InputError(directory.string(), "", "cannot create directory: " + error.message());
    }
  }
  temporary_ = destination_;
  temporary_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temporary_counter++);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void AtomicFile::commit() {
  fsync_path(temporary_, O_RDONLY);
  std::error_code error;
  fs::rename(temporary_, destination_, error);
  if (error) {
    throw InputError(destination_.string(), "", "cannot move output into place: " + error.message());
  }
  committed_ = true;
  const fs::path directory = destination_.parent_path().empty() ? fs::path(".") : destination_.parent_path();
  fsync_path(directory, O_RDONLY | O_DIRECTORY);
}

} // namespace hazsim
