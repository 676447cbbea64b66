// Temporary file + rename, with POSIX calls underneath the stream so that the errno of a
// failed write (ENOSPC, EDQUOT, EFBIG, EIO ...) reaches the message.

#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

#include <fmt/format.h>

#include "io/io_common.h"

namespace mrfmesh::io {

namespace {

// An output streambuf on a file descriptor that remembers the first errno.
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd), buffer_(1 << 16) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

  /// errno of the first failed write, 0 when every write succeeded.
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }

  std::streamsize xsputn(const char* s, std::streamsize n) override {
    // Large blocks go straight to the file instead of through the buffer.
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }

  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const bool ok = write_all(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok;
  }

  bool write_all(const char* data, std::size_t size) {
    if (error_ != 0) return false;
    while (size > 0) {
      const ssize_t done = ::write(fd_, data, size);
      if (done < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      data += done;
      size -= static_cast<std::size_t>(done);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

// The temporary file of the write in progress, for remove_pending_temporary_file (a signal
// handler): the name is copied to a static buffer and published before the file exists,
// and withdrawn once it has been renamed or removed. Outputs are written by one thread.
char g_pending_name[4096];
volatile std::sig_atomic_t g_pending = 0;

void publish_pending(const std::string& name) {
  if (name.size() >= sizeof g_pending_name) return;  // the handler then leaves it (very long path)
  std::memcpy(g_pending_name, name.c_str(), name.size() + 1);
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_pending = 1;
}

// Owns the temporary file until it has been renamed: every other way out of
// write_file_atomically (error or exception) closes and removes it.
struct TemporaryFile {
  std::string name;
  int fd = -1;
  bool renamed = false;

  ~TemporaryFile() {
    if (fd >= 0) ::close(fd);
    if (!renamed) ::unlink(name.c_str());
    g_pending = 0;
  }
};

std::string temporary_name(const std::filesystem::path& target) {
  // pid + counter: unique among concurrent writers, in this and other processes.
  static std::atomic<unsigned long> counter{0};
  const std::string name = fmt::format(".{}.tmp-{}-{}", target.filename().string(), ::getpid(), counter++);
  return (target.parent_path() / name).string();
}

[[noreturn]] void fail_errno(const std::string& path, const char* what, int error) {
  fail(path, fmt::format("{}: {}", what, std::strerror(error)));
}

}  // namespace

namespace {

// Creates the temporary file of `path` (published for the signal handler first), lets `fill`
// write it through its descriptor, then syncs, closes and renames it over `path`. Every way
// out before the rename (an error, an exception of `fill`) closes and removes it.
void write_through_temporary(const std::string& path, const std::function<void(TemporaryFile&)>& fill) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) fail(path, "cannot write: the path names a directory");

  TemporaryFile temp{temporary_name(target)};
  publish_pending(temp.name);
  temp.fd = ::open(temp.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (temp.fd < 0) {
    temp.renamed = true;  // nothing was created: nothing to remove
    fail_errno(path, "cannot write", errno);
  }
  // Replacing a file should not change who may read it.
  struct stat existing {};
  if (::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) ::fchmod(temp.fd, existing.st_mode & 07777);

  fill(temp);
  // Synced before the rename, or a crash could leave the new name on empty content.
  if (::fsync(temp.fd) != 0) fail_errno(path, "write failed", errno);
  const int fd = temp.fd;
  temp.fd = -1;
  if (::close(fd) != 0) fail_errno(path, "write failed", errno);  // NFS reports a full disk here
  if (::rename(temp.name.c_str(), path.c_str()) != 0) fail_errno(path, "cannot replace the file", errno);
  temp.renamed = true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  write_through_temporary(path, [&](TemporaryFile& temp) {
    FdStreamBuf buffer(temp.fd);
    std::ostream out(&buffer);
    write(out);
    out.flush();
    if (buffer.error() != 0) fail_errno(path, "write failed", buffer.error());
    if (!out) fail(path, "write failed: the output stream reported an error");
  });
}

void write_file_atomically_at(const std::string& path, const std::function<void(int, const std::string&)>& write) {
  write_through_temporary(path, [&](TemporaryFile& temp) { write(temp.fd, temp.name); });
}

void write_at(const std::string& path, int fd, std::uint64_t offset, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t done = ::pwrite(fd, data, size, static_cast<off_t>(offset));
    if (done < 0) {
      if (errno == EINTR) continue;
      fail_errno(path, "write failed", errno);
    }
    if (done == 0) fail(path, "write failed: the file system accepted no bytes");  // would loop forever
    data += done;
    size -= static_cast<std::size_t>(done);
    offset += static_cast<std::uint64_t>(done);
  }
}

void remove_pending_temporary_file() noexcept {
  if (g_pending) ::unlink(g_pending_name);
}

}  // namespace mrfmesh::io
