#include "util/file_checks.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

#include "util/input_error.h"

namespace skyshield::util {

void RequireReadableFile(const std::string& path) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw InputError::ForFile(path, errno == ENOENT ? "does not exist" : std::string("cannot be read: ") + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) throw InputError::ForFile(path, "is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError::ForFile(path, std::string("cannot be read: ") + std::strerror(errno));
}

}  // namespace skyshield::util
