// SPDX-License-Identifier: MIT
#include "drivers/file/frame_dir.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace lrnav::drv {

bool is_frame_file_name(const std::string& name) {
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return false;
  std::string ext = name.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "pgm" || ext == "ppm" || ext == "jpg" || ext == "jpeg";
}

Status list_frame_files(const std::string& dir, std::vector<std::string>& paths, std::string& error) {
  paths.clear();
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    const int e = errno;
    error = dir + ": " + std::strerror(e);
    return Status(Errc::io, e);
  }
  if (!S_ISDIR(st.st_mode)) {
    error = dir + ": not a directory";
    return Status(Errc::io, ENOTDIR);
  }
  DIR* d = ::opendir(dir.c_str());
  if (!d) {
    const int e = errno;
    error = dir + ": cannot open directory: " + std::strerror(e);
    return Status(Errc::io, e);
  }
  std::vector<std::string> names;
  while (const dirent* ent = ::readdir(d)) {
    const std::string name = ent->d_name;
    if (!is_frame_file_name(name)) continue;
    const std::string path = dir + "/" + name;
    struct stat fs {};
    if (::stat(path.c_str(), &fs) != 0 || !S_ISREG(fs.st_mode)) continue;
    names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  paths.reserve(names.size());
  for (const std::string& n : names) paths.push_back(dir + "/" + n);
  return {};
}

}  // namespace lrnav::drv
