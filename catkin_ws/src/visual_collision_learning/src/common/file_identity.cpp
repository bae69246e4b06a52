#include "visual_collision_learning/common/file_identity.h"

#include <sys/stat.h>

namespace visual_collision_learning {

std::optional<FileIdentity> fileIdentity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  FileIdentity id;
  id.device = static_cast<std::uint64_t>(st.st_dev);
  id.inode = static_cast<std::uint64_t>(st.st_ino);
  id.size = static_cast<std::int64_t>(st.st_size);
  id.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return id;
}

bool ChangedFileReader::readIfChanged(const std::string& path, const std::function<void(const std::string&)>& read) {
  const std::optional<FileIdentity> now = fileIdentity(path);
  if (now && now == last_read_) return false;
  last_read_.reset();
  read(path);
  last_read_ = now;  // as it was before the read: a file replaced meanwhile is read again next time
  return true;
}

}  // namespace visual_collision_learning
