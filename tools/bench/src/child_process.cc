#include "etde/bench/child_process.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

namespace etde::bench {

Child Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log,
            const std::vector<std::string>& extra_env) {
  std::vector<std::string> argv_s = {exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = extra_env;
  for (char** e = environ; *e != nullptr; ++e) env_s.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execve(exe.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return {pid, exe.substr(exe.rfind('/') + 1)};
}

void Stop(std::vector<Child>& children) {
  for (auto& c : children) kill(-c.pid, SIGTERM);
  for (auto& c : children) {
    for (int i = 0; i < 50; ++i) {
      if (waitpid(c.pid, nullptr, WNOHANG) == c.pid) {
        c.pid = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (c.pid > 0) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
    }
  }
  children.clear();
}

ProcStat ReadProcStat(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return {};
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  std::vector<std::string> f;
  while (rest >> field) f.push_back(field);
  if (f.size() < 13) return {};
  // Fields 10, 12, 14, 15 of stat (minflt, majflt, utime, stime) are 7, 9, 11, 12 here.
  return {(std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK)),
          std::stod(f[7]) + std::stod(f[9])};
}

ProcFootprint ReadProcFootprint(pid_t pid) {
  ProcFootprint p;
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream status(dir + "/status");
  std::string key;
  bool zombie = false;
  while (status >> key) {
    if (key == "State:") {
      std::string state;
      status >> state;
      zombie = state == "Z" || state == "X";
    } else if (key == "VmRSS:") {
      status >> p.rss_kb;
    } else if (key == "Threads:") {
      status >> p.threads;
    }
    status.ignore(1 << 16, '\n');
  }
  if (DIR* fd_dir = opendir((dir + "/fd").c_str())) {
    while (const dirent* e = readdir(fd_dir)) p.fds += e->d_name[0] != '.';
    closedir(fd_dir);
  }
  p.alive = p.threads > 0 && !zombie;
  return p;
}

}  // namespace etde::bench
