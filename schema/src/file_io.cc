// POSIX implementation of atomic writes and whole-file reads.
#include "graspdb/schema/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>
#include <vector>

namespace graspdb::schema {
namespace {

std::string Errno() { return std::strerror(errno); }

}  // namespace

namespace {

// Writes `size` bytes to a fresh temporary file beside `path`, flushed to
// disk; returns its name, or "" with `error` set (nothing left behind).
std::string WriteTemporary(const std::string& path, const void* data, std::size_t size, std::string* error) {
  // mkstemp in the target's own directory, so rename() never crosses file systems.
  std::vector<char> temp(path.begin(), path.end());
  const char suffix[] = ".tmp.XXXXXX";
  temp.insert(temp.end(), suffix, suffix + sizeof suffix);  // includes the NUL
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    *error = path + ": cannot create a temporary file beside it: " + Errno();
    return "";
  }
  const auto* p = static_cast<const char*>(data);
  std::size_t left = size;
  bool ok = true;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = path + ": write failed: " + Errno();
      ok = false;
      break;
    }
    p += n;
    left -= std::size_t(n);
  }
  // Readable by everyone like a normally created file (mkstemp makes 0600).
  if (ok && ::fchmod(fd, 0644) != 0) {
    *error = path + ": chmod failed: " + Errno();
    ok = false;
  }
  if (ok && ::fsync(fd) != 0) {
    *error = path + ": fsync failed: " + Errno();
    ok = false;
  }
  if (::close(fd) != 0 && ok) {
    *error = path + ": close failed: " + Errno();
    ok = false;
  }
  if (!ok) {
    ::unlink(temp.data());
    return "";
  }
  return temp.data();
}

}  // namespace

bool WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files, std::string* error) {
  std::vector<std::string> temps;
  auto remove_all = [](const std::vector<std::string>& names, size_t from) {
    for (size_t k = from; k < names.size(); ++k)
      if (!names[k].empty()) ::unlink(names[k].c_str());
  };
  for (const auto& [path, bytes] : files) {
    const std::string temp = WriteTemporary(path, bytes.data(), bytes.size(), error);
    if (temp.empty()) {
      remove_all(temps, 0);
      return false;
    }
    temps.push_back(temp);
  }
  // Each target that exists keeps its old contents under a second name (a
  // hard link, no copy) until every rename has succeeded: a rename that
  // fails half-way puts the earlier targets back, so the set is replaced
  // whole or not at all.
  std::vector<std::string> backups(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    struct stat st;
    // A new file has nothing to keep; a directory in the way makes its
    // rename fail, and is never replaced.
    if (::stat(files[i].first.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    backups[i] = temps[i] + ".old";
    if (::link(files[i].first.c_str(), backups[i].c_str()) != 0) {
      *error = files[i].first + ": cannot keep the old file while the new ones are put in place: " + Errno();
      backups[i].clear();
      remove_all(backups, 0);
      remove_all(temps, 0);
      return false;
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].first.c_str()) == 0) continue;
    *error = files[i].first + ": cannot rename the temporary file into place: " + Errno();
    for (size_t k = 0; k < i; ++k) {  // undo the renames done so far
      if (!backups[k].empty()) {
        ::rename(backups[k].c_str(), files[k].first.c_str());
        backups[k].clear();
      } else {
        ::unlink(files[k].first.c_str());
      }
    }
    remove_all(backups, 0);
    remove_all(temps, i);
    return false;
  }
  remove_all(backups, 0);
  return true;
}

bool WriteFileAtomically(const std::string& path, const void* data, std::size_t size, std::string* error) {
  return WriteFilesAtomically({{path, std::string(static_cast<const char*>(data), size)}}, error);
}

bool WriteFileAtomically(const std::string& path, std::string_view text, std::string* error) {
  return WriteFileAtomically(path, text.data(), text.size(), error);
}

bool FileBytes::Open(const std::string& path, std::string* error) {
  words_.reset();
  size_ = 0;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot open: " + Errno();
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    *error = path + (S_ISREG(st.st_mode) ? ": cannot stat: " + Errno() : std::string(": not a regular file"));
    ::close(fd);
    return false;
  }
  const std::size_t size = std::size_t(st.st_size);
  std::unique_ptr<std::uint64_t[]> words(new std::uint64_t[(size + 7) / 8]);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, reinterpret_cast<char*>(words.get()) + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // A file that shrank while it was read is as good as a failed read.
      *error =
          path + (n < 0 ? ": cannot read: " + Errno()
                        : ": cannot read: the file shrank to " + std::to_string(done) + " bytes while it was read");
      ::close(fd);
      return false;
    }
    done += std::size_t(n);
  }
  ::close(fd);
  words_ = std::move(words);
  size_ = size;
  return true;
}

}  // namespace graspdb::schema
