#include "base/file_system.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tubeswarm {

Entry entry_at(const std::string& given) {
  // "link/" and "link/." name what the link points to: lstat must see the link itself.
  std::string path = given;
  for (;;) {
    if (path.size() > 1 && path.back() == '/') path.pop_back();
    else if (path.size() > 2 && path.compare(path.size() - 2, 2, "/.") == 0) path.resize(path.size() - 2);
    else break;
  }
  struct stat s {};
  if (::lstat(path.c_str(), &s) != 0) return Entry::None;
  if (S_ISREG(s.st_mode)) return Entry::File;
  if (S_ISDIR(s.st_mode)) return Entry::Folder;
  if (S_ISLNK(s.st_mode)) return Entry::Link;
  return Entry::Other;
}

std::string entry_words(Entry entry) {
  switch (entry) {
    case Entry::None: return "nothing";
    case Entry::File: return "a file";
    case Entry::Folder: return "a folder";
    case Entry::Link: return "a symbolic link";
    case Entry::Other: break;
  }
  return "a device, FIFO or socket";
}

void check_file_target(const std::string& path, const std::string& what) {
  const Entry e = entry_at(path);
  if (e == Entry::None || e == Entry::File) return;
  throw std::runtime_error(what + " " + path + " is " + entry_words(e) +
                           (e == Entry::Link ? " (tubeswarm writes through no link it did not make)" : "") +
                           ": give the path of a regular file, or of none yet");
}

void check_folder_target(const std::string& path, const std::string& what) {
  const Entry e = entry_at(path);
  if (e == Entry::None || e == Entry::Folder) return;
  if (e == Entry::File) throw std::runtime_error(what + " " + path + " is a file, not a folder");
  throw std::runtime_error(what + " " + path + " is " + entry_words(e) +
                           (e == Entry::Link ? " (tubeswarm writes and deletes through no link it did not make)" : "") +
                           ": give a real folder, or a path where none is yet");
}

int create_new_file(const std::string& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) return -1;  // a folder there fails here (EISDIR)
  int fd;
  while ((fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666)) < 0 && errno == EINTR) {
  }
  return fd;
}

FILE* create_new_stream(const std::string& path) {
  const int fd = create_new_file(path);
  if (fd < 0) return nullptr;
  FILE* f = ::fdopen(fd, "wb");
  if (!f) ::close(fd);
  return f;
}

void write_atomically(const std::string& path, const std::string& content) {
  check_file_target(path, "the output file");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  FILE* f = create_new_stream(tmp);
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
}

}  // namespace tubeswarm
