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
  for (const auto& [path, bytes] : files) {
    const std::string temp = WriteTemporary(path, bytes.data(), bytes.size(), error);
    if (temp.empty()) {
      for (const std::string& t : temps) ::unlink(t.c_str());
      return false;
    }
    temps.push_back(temp);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      *error = files[i].first + ": cannot rename the temporary file into place: " + Errno();
      for (size_t k = i; k < temps.size(); ++k) ::unlink(temps[k].c_str());
      return false;
    }
  }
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
