#pragma once

// The copter's log table of contents (TOC): the variables a Crazyflie can log, by id, resolved by name
// ("stateEstimate.x"), since the ids differ between firmware builds (DESIGN §8). Downloaded once per TOC CRC and
// cached on disk, as cflib does (cflib/crazyflie/toccache.py: one file per CRC), in a format of this project's:
//   skyshield-log-toc 1 <crc> <count>
//   <id> <type> <group>.<name>        (one line per variable, type the log type code 1..8)

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "crtp/log_packets.h"

namespace skyshield::crazyflie {

class LogToc {
 public:
  LogToc() = default;
  LogToc(uint32_t crc, std::vector<crtp::LogTocItem> items);

  uint32_t crc() const { return crc_; }
  size_t size() const { return items_.size(); }
  const std::vector<crtp::LogTocItem>& items() const { return items_; }
  /// The variable "group.name", if the copter has it.
  std::optional<crtp::LogTocItem> Find(const std::string& full_name) const;

  /// Where TOCs are cached by default: $XDG_CACHE_HOME/skyshield/crazyflie-toc, else
  /// $HOME/.cache/skyshield/crazyflie-toc, else none (empty).
  static std::string DefaultCacheDir();
  /// The cache file of `crc` in `dir`: DIR/log_toc_<crc as 8 hex digits>.txt.
  static std::string CachePath(const std::string& dir, uint32_t crc);
  /// Writes the cache file (creating `dir`); false with `error` set when it cannot (the flight goes on).
  bool Save(const std::string& dir, std::string* error) const;
  /// The cached TOC of `crc`, if a valid file is there; a malformed or mismatching file is ignored (nullopt,
  /// `error` says why) and the TOC is downloaded again.
  static std::optional<LogToc> Load(const std::string& dir, uint32_t crc, uint16_t expected_count, std::string* error);

 private:
  uint32_t crc_ = 0;
  std::vector<crtp::LogTocItem> items_;
  std::map<std::string, size_t> by_name_;
};

}  // namespace skyshield::crazyflie
