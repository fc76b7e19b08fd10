#pragma once
// Private to the io library: a file's bytes for the readers that parse them in one pass (OBJ, OFF).
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "basin/error.hpp"

namespace basin::detail {

// The file's bytes: mapped (no copy, no zeroing) where it is a regular file, else read.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(IoError::Kind::kUnreadable, path, "cannot be opened for reading");
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p =
          ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        map_ = static_cast<const char*>(p);
        size_ = static_cast<size_t>(st.st_size);
      }
    }
    if (!map_) {
      char chunk[1 << 14];
      for (ssize_t n; (n = ::read(fd, chunk, sizeof chunk)) != 0;) {
        if (n < 0) {
          ::close(fd);
          throw IoError(IoError::Kind::kUnreadable, path, "read error");
        }
        copy_.insert(copy_.end(), chunk, chunk + n);
      }
      size_ = copy_.size();
    }
    ::close(fd);
  }
  ~FileBytes() {
    if (map_) ::munmap(const_cast<char*>(map_), size_);
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  const char* data() const { return map_ ? map_ : copy_.data(); }
  size_t size() const { return size_; }

 private:
  const char* map_ = nullptr;
  size_t size_ = 0;
  std::vector<char> copy_;
};

}  // namespace basin::detail
