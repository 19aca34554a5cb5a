#include "image_paths.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace cyclops::tools {
namespace {

namespace fs = std::filesystem;

// "calibration2" before "calibration10": digit runs compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b) {
  const auto is_digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (!is_digit(a[i]) || !is_digit(b[j])) {
      if (a[i] != b[j]) {
        return a[i] < b[j];
      }
      ++i;
      ++j;
      continue;
    }
    // Without leading zeros, the longer run is the larger number.
    while (i + 1 < a.size() && a[i] == '0' && is_digit(a[i + 1])) {
      ++i;
    }
    while (j + 1 < b.size() && b[j] == '0' && is_digit(b[j + 1])) {
      ++j;
    }
    std::size_t ie = i;
    std::size_t je = j;
    while (ie < a.size() && is_digit(a[ie])) {
      ++ie;
    }
    while (je < b.size() && is_digit(b[je])) {
      ++je;
    }
    if (ie - i != je - j) {
      return ie - i < je - j;
    }
    if (const int c = a.compare(i, ie - i, b, j, je - j); c != 0) {
      return c < 0;
    }
    i = ie;
    j = je;
  }
  return a.size() - i < b.size() - j;
}

bool IsImageFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".pgm" ||
         ext == ".ppm" || ext == ".tif" || ext == ".tiff";
}

}  // namespace

bool ExpandImagePaths(const std::vector<std::string>& args, std::vector<std::string>& paths) {
  for (const std::string& arg : args) {
    std::vector<std::string> found;
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      for (const auto& entry : fs::directory_iterator(arg, ec)) {
        if (entry.is_regular_file() && IsImageFile(entry.path())) {
          found.push_back(entry.path().string());
        }
      }
      if (ec) {
        std::fprintf(stderr, "cyclops-calibrate: %s: %s\n", arg.c_str(), ec.message().c_str());
        return false;
      }
      if (found.empty()) {
        std::fprintf(stderr, "cyclops-calibrate: %s: no image files in the directory\n",
                     arg.c_str());
        return false;
      }
    } else if (fs::exists(arg, ec)) {
      found.push_back(arg);
    } else {
      glob_t matches{};
      if (glob(arg.c_str(), 0, nullptr, &matches) == 0) {
        for (std::size_t i = 0; i < matches.gl_pathc; ++i) {
          found.emplace_back(matches.gl_pathv[i]);
        }
      }
      globfree(&matches);
      if (found.empty()) {
        std::fprintf(stderr, "cyclops-calibrate: %s: no such file or directory\n", arg.c_str());
        return false;
      }
    }
    std::sort(found.begin(), found.end(), NaturalLess);
    paths.insert(paths.end(), found.begin(), found.end());
  }
  return true;
}

}  // namespace cyclops::tools
