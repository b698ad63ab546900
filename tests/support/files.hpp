#pragma once
// Scratch folders for the tests that write files, and the names io/ gives its temporaries.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace flatflight::testing {

// An empty folder under the system's temporary folder, unique to this process and name.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("flatflight_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The entries of `folder` named as io/'s temporaries are (".ff-<hash>-<random>.part|tmp|..."),
// sorted.
inline std::vector<std::string> temporaries(const std::filesystem::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".ff-", 0) == 0) out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Starts argv[0] with argv in a child whose output goes to /dev/null; returns its pid.
inline pid_t spawn_quietly(const std::vector<std::string>& argv) {
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace flatflight::testing
