// The deployment description (deploy/hosts.yaml): the networks of the system (the PIG's
// on-board link, the tether to the surface station), the hosts with their interface on each
// network, and which components run on which host and network. From it, one Cyclone DDS
// profile per host and network: that interface only, multicast off, every host of the network
// as a unicast peer, the socket buffers and the message size. Nobody hand-edits addresses in
// per-board XML files (deploy/README.md, "Across boards").
#pragma once

#include <map>
#include <string>
#include <vector>

namespace etde::deploy {

// Cyclone settings every profile of a network gets (a network may override the system's).
struct CycloneSettings {
  std::string max_message_size = "65500B";
  std::string socket_receive_buffer_min = "32MiB";  // demanded: start-up fails if not granted
  std::string socket_send_buffer = "4MiB";
  std::string lease_duration = "2s";
  int max_auto_participant_index = 16;  // participants per host and domain
};

struct Network {
  std::string name;
  int domain = 0;  // the DDS domain id its components use (etde --domain)
  std::string description;
  CycloneSettings cyclone;
};

struct Interface {
  std::string network;
  std::string name;     // the interface on this host, e.g. eth0
  std::string address;  // its IPv4 address
};

struct Host {
  std::string name;
  std::vector<Interface> interfaces;  // one per network the host is on
  // network -> components whose participant joins that network on this host
  std::map<std::string, std::vector<std::string>> run;
  const Interface* On(const std::string& network) const;
};

struct Deployment {
  std::string source;  // the file it was read from (for messages)
  std::vector<Network> networks;
  std::vector<Host> hosts;
  const Network* FindNetwork(const std::string& name) const;
  const Host* FindHost(const std::string& name) const;
};

// Components a deployment may place (the executables are etde-<name>).
const std::vector<std::string>& KnownComponents();

// Reads and checks a deployment description. Throws io::ConfigError naming the file, the line
// and the key, and what to write instead, on bad YAML or a bad description.
Deployment LoadDeployment(const std::string& path);
// The same from YAML text (`source` names it in messages).
Deployment ParseDeployment(const std::string& yaml_text, const std::string& source);

// The Cyclone XML profile of `host` on `network` (the host must have an interface there).
std::string RenderProfile(const Deployment& d, const Host& host, const Network& network);
// The file name of that profile: "<host>-<network>.xml".
std::string ProfileFileName(const Host& host, const Network& network);

}  // namespace etde::deploy
