#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace visual_collision_learning {

/// Which version of a file is on disk: device, inode, size and modification time. A file replaced atomically
/// (writeFileAtomically: a new inode) or rewritten in place (size or mtime) has another identity, so a reader can
/// skip reading again a file that has not changed since it last read it.
struct FileIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  std::int64_t size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileIdentity& o) const {
    return device == o.device && inode == o.inode && size == o.size && mtime_ns == o.mtime_ns;
  }
  bool operator!=(const FileIdentity& o) const { return !(*this == o); }
};

/// The identity of the file at `path` now, or nothing when there is none (missing, or not readable by stat).
std::optional<FileIdentity> fileIdentity(const std::string& path);

/// Reads a file again only when it has changed: `read(path)` runs unless the file is the version of the last read
/// that returned. A read that throws is forgotten (the next call tries again) and its exception propagates; a
/// missing file is always tried, so that `read` can say what is wrong with it.
class ChangedFileReader {
 public:
  /// Whether `read` ran.
  bool readIfChanged(const std::string& path, const std::function<void(const std::string&)>& read);

 private:
  std::optional<FileIdentity> last_read_;
};

}  // namespace visual_collision_learning
