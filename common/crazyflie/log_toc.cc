#include "crazyflie/log_toc.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace skyshield::crazyflie {

LogToc::LogToc(uint32_t crc, std::vector<crtp::LogTocItem> items) : crc_(crc), items_(std::move(items)) {
  for (size_t i = 0; i < items_.size(); ++i) by_name_[items_[i].group + "." + items_[i].name] = i;
}

std::optional<crtp::LogTocItem> LogToc::Find(const std::string& full_name) const {
  const auto it = by_name_.find(full_name);
  if (it == by_name_.end()) return std::nullopt;
  return items_[it->second];
}

std::string LogToc::DefaultCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::string(xdg) + "/skyshield/crazyflie-toc";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') return std::string(home) + "/.cache/skyshield/crazyflie-toc";
  return "";
}

std::string LogToc::CachePath(const std::string& dir, uint32_t crc) {
  char name[32];
  std::snprintf(name, sizeof name, "log_toc_%08x.txt", crc);
  return (std::filesystem::path(dir) / name).string();
}

bool LogToc::Save(const std::string& dir, std::string* error) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string path = CachePath(dir, crc_);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary);
    if (!out) {
      if (error) *error = temporary + ": cannot be written";
      return false;
    }
    out << "skyshield-log-toc 1 " << crc_ << ' ' << items_.size() << '\n';
    for (const crtp::LogTocItem& item : items_) {
      out << item.id << ' ' << static_cast<int>(item.type) << ' ' << item.group << '.' << item.name << '\n';
    }
    if (!out) {
      if (error) *error = temporary + ": write failed";
      return false;
    }
  }
  std::filesystem::rename(temporary, path, ec);  // whole files only: a reader never sees half of one
  if (ec) {
    if (error) *error = path + ": " + ec.message();
    return false;
  }
  return true;
}

std::optional<LogToc> LogToc::Load(const std::string& dir, uint32_t crc, uint16_t expected_count, std::string* error) {
  const std::string path = CachePath(dir, crc);
  std::ifstream in(path);
  if (!in) {
    if (error) *error = path + ": not cached";
    return std::nullopt;
  }
  auto bad = [&](const std::string& why) -> std::optional<LogToc> {
    if (error) *error = path + ": " + why + " (ignored; the TOC is downloaded again)";
    return std::nullopt;
  };
  std::string magic;
  int version = 0;
  uint64_t file_crc = 0, count = 0;
  if (!(in >> magic >> version >> file_crc >> count) || magic != "skyshield-log-toc" || version != 1) return bad("not a TOC cache file");
  if (file_crc != crc || count != expected_count) return bad("CRC or count differs from the copter's");
  std::vector<crtp::LogTocItem> items;
  items.reserve(count);
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t id = 0;
    int type = 0;
    std::string full;
    if (!(in >> id >> type >> full)) return bad("truncated at variable " + std::to_string(i));
    const size_t dot = full.find('.');
    if (id > 0xFFFE || type < 1 || type > 255 || !crtp::IsLogVariableType(static_cast<uint8_t>(type)) || dot == std::string::npos) {
      return bad("malformed variable line " + std::to_string(i + 2));
    }
    crtp::LogTocItem item;
    item.id = static_cast<uint16_t>(id);
    item.type = static_cast<crtp::LogVariableType>(type);
    item.group = full.substr(0, dot);
    item.name = full.substr(dot + 1);
    items.push_back(std::move(item));
  }
  return LogToc(crc, std::move(items));
}

}  // namespace skyshield::crazyflie
