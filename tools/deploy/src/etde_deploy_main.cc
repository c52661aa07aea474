// etde-deploy: writes every host's Cyclone DDS profile from the deployment description
// (deploy/hosts.yaml, deploy/lab/hosts.yaml), and says which components start on each host
// with which profile and domain.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "etde/deploy/hosts.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"

namespace {

struct Options {
  std::string hosts_file;
  std::string out_dir;
  std::string only_host;
  bool check = false;
};

int Run(const Options& o) {
  using namespace etde::deploy;
  const Deployment d = LoadDeployment(o.hosts_file);
  if (!o.only_host.empty() && d.FindHost(o.only_host) == nullptr) {
    throw etde::io::ConfigError("--host " + o.only_host + ": no such host in " + o.hosts_file);
  }
  if (o.check) {
    std::printf("%s: %zu networks, %zu hosts: ok\n", o.hosts_file.c_str(), d.networks.size(),
                d.hosts.size());
    return etde::io::kExitOk;
  }
  if (o.out_dir.empty()) throw etde::io::ConfigError("--out DIR is required (or --check)");
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw etde::io::IoError(o.out_dir + ": cannot create the directory: " + ec.message());
  for (const Host& h : d.hosts) {
    if (!o.only_host.empty() && h.name != o.only_host) continue;
    for (const Interface& i : h.interfaces) {
      const Network& n = *d.FindNetwork(i.network);
      const std::string path = o.out_dir + "/" + ProfileFileName(h, n);
      std::ofstream out(path);
      out << RenderProfile(d, h, n);
      if (!out) throw etde::io::IoError(path + ": cannot write the profile");
      std::string comps;
      if (const auto r = h.run.find(n.name); r != h.run.end()) {
        for (const auto& c : r->second) comps += " etde-" + c;
      }
      std::printf("%-10s %-8s domain %-3d %-16s %s  runs:%s\n", h.name.c_str(), n.name.c_str(),
                  n.domain, i.name.c_str(), path.c_str(), comps.empty() ? " -" : comps.c_str());
    }
  }
  return etde::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-deploy: one Cyclone DDS profile per host and network from a deployment\n"
      "description (deploy/hosts.yaml): the host's interface on that network, multicast off,\n"
      "every host of the network as a unicast peer, socket buffers, message size. Writes\n"
      "OUT/<host>-<network>.xml and prints, per profile, its domain and the components that use\n"
      "it (start them with CYCLONEDDS_URI=file://<profile> and --domain <domain>;\n"
      "etde-tether takes the on-board and the tether profile). deploy/README.md, \"Across "
      "boards\"."};
  Options o;
  app.add_option("hosts", o.hosts_file, "the deployment description (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "directory to write the profiles into");
  app.add_option("--host", o.only_host, "write only this host's profiles");
  app.add_flag("--check", o.check, "only check the description, write nothing");
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors("etde-deploy", [&] { return Run(o); });
}
