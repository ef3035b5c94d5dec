#pragma once

#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace skyshield::testing {

/// A DDS domain id no other concurrently running test holds: an flock on /tmp/skyshield-domains/<id>.lock,
/// released when the lease (or the process) goes away. Integration tests each take one, so that ctest -j can
/// run them side by side without their participants meeting.
class DomainLease {
 public:
  explicit DomainLease(int first = 100, int last = 199) {
    mkdir("/tmp/skyshield-domains", 0777);
    for (int id = first; id <= last; ++id) {
      const std::string path = "/tmp/skyshield-domains/" + std::to_string(id) + ".lock";
      const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fd_ = fd;
        id_ = id;
        return;
      }
      close(fd);
    }
    throw std::runtime_error("no free DDS domain id in the test range");
  }
  ~DomainLease() {
    if (fd_ >= 0) close(fd_);
  }
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int id() const { return id_; }

 private:
  int fd_ = -1;
  int id_ = -1;
};

}  // namespace skyshield::testing
